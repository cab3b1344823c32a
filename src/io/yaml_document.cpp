// balsim — the one entry from text to a YAML document for every YAML reader (vehicle files,
// their cases, dispersion files): exactly one document, syntax errors as InputError with
// file:line:column.
//
// Why not YAML::LoadAll: in yaml-cpp 0.7 a token that cannot start a node at document level
// (a stray ',' ']' '}' — e.g. a comment's continuation line that begins with a comma) is not
// consumed by the parser. Parser::HandleNextDocument then reports an empty document, again
// and again at the same token, and LoadAll appends null documents until memory runs out (a
// 3.5-KB file grew to gigabytes; fuzz/corpus/yaml/stray_comma_document.yaml). Here the
// documents are first counted with a parser that records only where each one starts: a
// document that starts where the previous one started means the parser made no progress,
// and is reported as the unexpected character there. Then the single document is built with
// YAML::Load, which reads one document only. Both passes are linear in the file's size.
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>
#include <yaml-cpp/yaml.h>

#include <sstream>
#include <vector>

#include "balsim/error.hpp"
#include "vehicle_yaml_sections.hpp"

namespace balsim {
namespace {

/// Records each document's start mark; ignores the content.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& m) override { starts.push_back(m); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

[[noreturn]] void fail_at(const std::string& source, const YAML::Mark& m, const std::string& what) {
  throw InputError(source, m.is_null() ? 0 : m.line + 1, m.is_null() ? 0 : m.column + 1, "", what);
}

}  // namespace

YAML::Node load_yaml_document(const std::string& text, const std::string& source_name) {
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentStarts docs;
    // At most three documents are parsed: one is the answer, a second is refused, and a
    // third is needed only to tell a real second document from a stuck parser.
    while (docs.starts.size() < 3 && parser.HandleNextDocument(docs)) {
      const std::size_t n = docs.starts.size();
      if (n >= 2 && docs.starts[n - 1].pos == docs.starts[n - 2].pos) {
        const YAML::Mark& m = docs.starts[n - 1];
        const std::size_t p = static_cast<std::size_t>(m.pos);
        const std::string c = p < text.size() ? std::string(1, text[p]) : std::string("end of file");
        fail_at(source_name, m,
                "YAML syntax error: unexpected '" + c +
                    "' outside [ ] or { }; expected a key, a value or a list item (a comment "
                    "continued on a new line needs its own '#')");
      }
    }
    if (docs.starts.size() > 1)  // a second document would be silently ignored: refuse it
      fail_at(source_name, docs.starts[1],
              "the file holds more than one YAML document (separated by '---' or '...'); "
              "expected one vehicle document");
    if (docs.starts.empty()) return YAML::Node();
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail_at(source_name, e.mark, "YAML syntax error: " + e.msg);
  }
}

}  // namespace balsim

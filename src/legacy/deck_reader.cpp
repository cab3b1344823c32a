// balsim — reads a BALSIM card-image deck in the order of subroutine INPUT (listing A1.5,
// seed lines ~2112–2190), which agrees with the A1.2 card list items 1–23:
//   7I2 cards: fields of 2 columns; 8F10.2 cards: fields of 10 columns.
// A line is one card; short lines are padded with blanks to 80 columns (blank = 0); columns
// after the last field a READ consumes are ignored (as FORTRAN does: labels may go there).
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "balsim/error.hpp"
#include "balsim/legacy/deck.hpp"
#include "balsim/io/vehicle_loader.hpp"

namespace balsim {
namespace {

constexpr int kColumns = 80;
constexpr int kRealWidth = 10, kRealDecimals = 2, kIntWidth = 2;

std::string idx(const std::string& name, int i) { return name + "(" + std::to_string(i) + ")"; }
std::string idx(const std::string& name, int j, int i) {
  return name + "(" + std::to_string(j) + "," + std::to_string(i) + ")";
}

class CardReader {
 public:
  CardReader(const std::string& text, std::string source, Deck& deck)
      : source_(std::move(source)), deck_(deck) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines_.push_back(line);
    }
  }

  /// Advances to the next card. `item` is the A1.2 card-list item, `what` names the card's
  /// contents, `first_key` the variable blamed when the card is missing.
  void next(int item, const std::string& what, const std::string& first_key) {
    item_ = item;
    what_ = what;
    if (number_ >= static_cast<int>(lines_.size()))
      throw InputError(source_, number_ + 1, 1, first_key,
                       "card " + std::to_string(number_ + 1) + " (A1.2 item " +
                           std::to_string(item) + ": " + what + ") is missing: the file ends after " +
                           std::to_string(number_) + " cards");
    card_ = lines_[number_++];
    if (card_.size() < kColumns) card_.resize(kColumns, ' ');
  }

  double real(int field, const std::string& key) {
    const int col = field * kRealWidth + 1;
    const std::string text = card_.substr(col - 1, kRealWidth);
    const DeckField f = decode_f_field(text, kRealDecimals);
    if (!f.ok) bad_field(col, kRealWidth, key, text, f.error, "an F10.2 real");
    deck_.where[key] = {number_, col, kRealWidth};
    return f.value;
  }

  int integer(int field, const std::string& key) {
    const int col = field * kIntWidth + 1;
    const std::string text = card_.substr(col - 1, kIntWidth);
    const DeckField f = decode_i_field(text);
    if (!f.ok) bad_field(col, kIntWidth, key, text, f.error, "an I2 integer (right-justified)");
    deck_.where[key] = {number_, col, kIntWidth};
    last_blank_ = f.blank;
    return static_cast<int>(f.value);
  }

  /// Rejects a count outside [lo, hi]; `why` explains the limit.
  void check(int value, int lo, int hi, const std::string& key, const std::string& why) {
    if (value >= lo && value <= hi) return;
    const DeckLocation& at = deck_.where.at(key);
    throw InputError(source_, at.card, at.column, key,
                     where(at.column, kIntWidth) + ": " + key + " = " + std::to_string(value) +
                         (last_blank_ ? " (blank field = 0)" : "") + "; expected " +
                         std::to_string(lo) + " to " + std::to_string(hi) + " (" + why + ")");
  }

  /// Rejects non-blank cards after the last one INPUT reads.
  void finish() {
    deck_.cards = number_;
    for (std::size_t i = number_; i < lines_.size(); ++i)
      if (lines_[i].find_first_not_of(" \t") != std::string::npos)
        throw InputError(source_, static_cast<int>(i) + 1, 1, "NFIN",
                         "card " + std::to_string(i + 1) + " is not blank, but the counts of this "
                         "deck end it at card " + std::to_string(number_) +
                         " (NFIN); a count above it (NMACH, NTTHR, NALTW, NALTA...) is too small?");
  }

  std::string where(int col, int width) const {
    return "card " + std::to_string(number_) + " (A1.2 item " + std::to_string(item_) + ": " +
           what_ + "), columns " + std::to_string(col) + "-" + std::to_string(col + width - 1);
  }

 private:
  [[noreturn]] void bad_field(int col, int width, const std::string& key, const std::string& text,
                              const std::string& error, const std::string& expected) const {
    throw InputError(source_, number_, col, key,
                     where(col, width) + " hold \"" + text + "\", which " + error + "; expected " +
                         expected + ", blank = 0");
  }

  std::string source_;
  Deck& deck_;
  std::vector<std::string> lines_;
  std::string card_, what_;
  int number_ = 0, item_ = 0;
  bool last_blank_ = false;
};

void read_motor(CardReader& c, Deck& d, int i) {
  const std::string n = std::to_string(i);
  DeckMotorType m;
  c.next(16, "motor type " + n + ": WTE, WTPR, SPIMP, CTHR, CTHRT", idx("WTE", i));
  m.wte = c.real(0, idx("WTE", i));
  m.wtpr = c.real(1, idx("WTPR", i));
  m.spimp = c.real(2, idx("SPIMP", i));
  m.cthr = c.real(3, idx("CTHR", i));
  m.cthrt = c.real(4, idx("CTHRT", i));
  c.next(16, "motor type " + n + ": NTTHR", idx("NTTHR", i));
  m.ntthr = c.integer(0, idx("NTTHR", i));
  c.check(m.ntthr, 2, kDeckMaxThrustPoints, idx("NTTHR", i),
          "A1.2 item 49: at most 100 points; INTPL needs a segment, so at least 2");
  for (int j = 1; j <= m.ntthr; ++j) {
    c.next(16, "motor type " + n + ", thrust row " + std::to_string(j) + ": TTHRT, TTHR",
           idx("TTHRT", j, i));
    m.tthrt.push_back(c.real(0, idx("TTHRT", j, i)));
    m.tthr.push_back(c.real(1, idx("TTHR", j, i)));
  }
  d.motors.push_back(std::move(m));
}

void read_stage(CardReader& c, Deck& d, int i) {
  const std::string n = "stage " + std::to_string(i);
  DeckStage s;
  c.next(18, n + ": NTYPE, NMOT", idx("NTYPE", i));
  s.ntype = c.integer(0, idx("NTYPE", i));
  c.check(s.ntype, 1, d.mtype, idx("NTYPE", i),
          "A1.2 item 55: a motor type 1 to MTYPE = " + std::to_string(d.mtype));
  s.nmot = c.integer(1, idx("NMOT", i));
  c.check(s.nmot, 1, kDeckMaxMotorsPerStage, idx("NMOT", i), "A1.2 item 56: NMOT(I) <= 3");
  c.next(18, n + ": TIG, XTHR, RTHR, PTHR, DTHR, ATHR", idx("TIG", i));
  s.tig = c.real(0, idx("TIG", i));
  s.xthr = c.real(1, idx("XTHR", i));
  s.rthr = c.real(2, idx("RTHR", i));
  s.pthr = c.real(3, idx("PTHR", i));
  s.dthr = c.real(4, idx("DTHR", i));
  s.athr = c.real(5, idx("ATHR", i));
  c.next(18, n + ": XEMPT, XPROP, REMPT, RPROP, PEMPT, PPROP", idx("XEMPT", i));
  s.xempt = c.real(0, idx("XEMPT", i));
  s.xprop = c.real(1, idx("XPROP", i));
  s.rempt = c.real(2, idx("REMPT", i));
  s.rprop = c.real(3, idx("RPROP", i));
  s.pempt = c.real(4, idx("PEMPT", i));
  s.pprop = c.real(5, idx("PPROP", i));
  c.next(18, n + ": TORQL, TCCD, TCCL, TCCP", idx("TORQL", i));
  s.torql = c.real(0, idx("TORQL", i));
  s.tccd = c.real(1, idx("TCCD", i));
  s.tccl = c.real(2, idx("TCCL", i));
  s.tccp = c.real(3, idx("TCCP", i));
  d.stages.push_back(s);
}

}  // namespace

Deck parse_deck(const std::string& text, const std::string& source_name) {
  Deck d;
  d.source = source_name;
  CardReader c(text, source_name, d);
  c.next(1, "NOROL, NCOUT, NIOUT", "NOROL");
  d.norol = c.integer(0, "NOROL");
  d.ncout = c.integer(1, "NCOUT");
  d.niout = c.integer(2, "NIOUT");
  c.check(d.norol, -1, 1, "NOROL", "A1.2 item 1: 1, 0 or -1");
  c.next(2, "DEL1, DEL2, TSTOP, ALTST, DELPT", "DEL1");
  d.del1 = c.real(0, "DEL1"), d.del2 = c.real(1, "DEL2"), d.tstop = c.real(2, "TSTOP");
  d.altst = c.real(3, "ALTST"), d.delpt = c.real(4, "DELPT");
  c.next(3, "SGUID, SFRLN", "SGUID");
  d.sguid = c.real(0, "SGUID"), d.sfrln = c.real(1, "SFRLN");
  c.next(4, "XIO, YIO, ALTO", "XIO");
  d.xio = c.real(0, "XIO"), d.yio = c.real(1, "YIO"), d.alto = c.real(2, "ALTO");
  c.next(5, "UO, VO, WO", "UO");
  d.uo = c.real(0, "UO"), d.vo = c.real(1, "VO"), d.wo = c.real(2, "WO");
  c.next(6, "THETO, PSIO, PHIO", "THETO");
  d.theto = c.real(0, "THETO"), d.psio = c.real(1, "PSIO"), d.phio = c.real(2, "PHIO");
  c.next(7, "PO, QO, RO", "PO");
  d.po = c.real(0, "PO"), d.qo = c.real(1, "QO"), d.ro = c.real(2, "RO");
  c.next(8, "CLP, CMQ, CLDA, DELTF, B, SREF", "CLP");
  d.clp = c.real(0, "CLP"), d.cmq = c.real(1, "CMQ"), d.clda = c.real(2, "CLDA");
  d.deltf = c.real(3, "DELTF"), d.b = c.real(4, "B"), d.sref = c.real(5, "SREF");
  c.next(9, "CLFIN, DDFIN, CPFIN, PHFIN, FIFAC", "CLFIN");
  d.clfin = c.real(0, "CLFIN"), d.ddfin = c.real(1, "DDFIN"), d.cpfin = c.real(2, "CPFIN");
  d.phfin = c.real(3, "PHFIN"), d.fifac = c.real(4, "FIFAC");
  c.next(10, "DXCP, FXCN, FXCD", "DXCP");
  d.dxcp = c.real(0, "DXCP"), d.fxcn = c.real(1, "FXCN"), d.fxcd = c.real(2, "FXCD");

  c.next(11, "NMACH", "NMACH");
  d.nmach = c.integer(0, "NMACH");
  c.check(d.nmach, 2, kDeckMaxMach, "NMACH",
          "A1.2 item 29: at most 20; INTEQ needs a segment, so at least 2");
  for (int i = 1; i <= d.nmach; ++i) {
    c.next(12, "Mach row " + std::to_string(i) + ": AMACH, CDOT, CNAT, XCPT", idx("AMACH", i));
    DeckMachRow r;
    r.amach = c.real(0, idx("AMACH", i)), r.cdot = c.real(1, idx("CDOT", i));
    r.cnat = c.real(2, idx("CNAT", i)), r.xcpt = c.real(3, idx("XCPT", i));
    d.mach.push_back(r);
  }
  c.next(13, "WTAPE, XCGTP, RCGTP, PCGTP, XIXTP, XIYTP, DIYZ", "WTAPE");
  d.wtape = c.real(0, "WTAPE"), d.xcgtp = c.real(1, "XCGTP"), d.rcgtp = c.real(2, "RCGTP");
  d.pcgtp = c.real(3, "PCGTP"), d.xixtp = c.real(4, "XIXTP"), d.xiytp = c.real(5, "XIYTP");
  d.diyz = c.real(6, "DIYZ");
  c.next(14, "WPLD, XCGPL, RCGPL, PCGPL", "WPLD");
  d.wpld = c.real(0, "WPLD"), d.xcgpl = c.real(1, "XCGPL"), d.rcgpl = c.real(2, "RCGPL");
  d.pcgpl = c.real(3, "PCGPL");

  c.next(15, "MTYPE", "MTYPE");
  d.mtype = c.integer(0, "MTYPE");
  c.check(d.mtype, 1, kDeckMaxMotorTypes, "MTYPE", "A1.2 item 45: at most 5 motor types");
  for (int i = 1; i <= d.mtype; ++i) read_motor(c, d, i);

  c.next(17, "NKICK", "NKICK");
  d.nkick = c.integer(0, "NKICK");
  c.check(d.nkick, 1, kDeckMaxStages, "NKICK", "A1.2 item 54: at most 10 stages");
  for (int i = 1; i <= d.nkick; ++i) read_stage(c, d, i);

  c.next(19, "NALTW", "NALTW");
  d.naltw = c.integer(0, "NALTW");
  c.check(d.naltw, -9, kDeckMaxWind, "NALTW", "A1.2 item 71: at most 100; <= 0 means no rows");
  for (int i = 1; i <= d.naltw; ++i) {
    c.next(20, "wind row " + std::to_string(i) + ": ALTW, WIXA, WIYA, WIZA", idx("ALTW", i));
    DeckWindRow w;
    w.altw = c.real(0, idx("ALTW", i)), w.wixa = c.real(1, idx("WIXA", i));
    w.wiya = c.real(2, idx("WIYA", i)), w.wiza = c.real(3, idx("WIZA", i));
    d.wind.push_back(w);
  }
  c.next(21, "NALTA", "NALTA");
  d.nalta = c.integer(0, "NALTA");
  c.check(d.nalta, -9, kDeckMaxAtmos, "NALTA", "A1.2 item 76: at most 100; <= 0 means no rows");
  for (int i = 1; i <= d.nalta; ++i) {
    c.next(22, "atmosphere row " + std::to_string(i) + ": ALTA, TMPR, PRES", idx("ALTA", i));
    DeckAtmosRow a;
    a.alta = c.real(0, idx("ALTA", i)), a.tmpr = c.real(1, idx("TMPR", i));
    a.pres = c.real(2, idx("PRES", i));
    d.atmos.push_back(a);
  }
  c.next(23, "NFIN", "NFIN");
  d.nfin = c.integer(0, "NFIN");
  c.check(d.nfin, 1, kDeckMaxCases, "NFIN", "A1.2 item 80: 1 to 100 cases");
  c.finish();
  return d;
}

Deck read_deck(const std::string& path) {
  return parse_deck(read_input_file(path, "a card-image deck"), path);
}

}  // namespace balsim

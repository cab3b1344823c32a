// balsim tests — the 1983 input decks under tests/fixtures/, shared by the deck reader and
// deck conversion tests. Include after the Boost.Test header (the module is defined there).
#pragma once

#include <boost/test/unit_test.hpp>

#include <fstream>
#include <string>
#include <vector>

namespace balsim::testing {

/// Path of a fixture file.
inline std::string fixture(const std::string& name) {
  return std::string(BALSIM_SOURCE_DIR) + "/tests/fixtures/" + name;
}

/// The fixture's lines (the test stops if it is missing or empty).
inline std::vector<std::string> lines_of(const std::string& name) {
  std::ifstream in(fixture(name));
  std::vector<std::string> v;
  for (std::string l; std::getline(in, l);) v.push_back(l);
  BOOST_REQUIRE(!v.empty());
  return v;
}

}  // namespace balsim::testing

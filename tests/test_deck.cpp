// Tests of the BALSIM card-image deck reader: the F10.2 / I2 field rules, the fixtures in
// tests/fixtures (card counts, values, locations) and one InputError per error class.
// Values read from decimal text are compared exactly: the reader rounds the decimal string
// once (std::from_chars), exactly as the compiler rounds the same literal.
#define BOOST_TEST_MODULE deck
#include <boost/test/unit_test.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "balsim/error.hpp"
#include "balsim/legacy/deck.hpp"
#include "deck_fixtures.hpp"

using namespace balsim;

namespace {

using balsim::testing::fixture;
using balsim::testing::lines_of;

std::string join(const std::vector<std::string>& v, const std::string& eol = "\n") {
  std::string s;
  for (const auto& l : v) s += l + eol;
  return s;
}

// Parses `text`, requires an InputError and returns it.
InputError parse_error(const std::string& text, const std::string& name = "inline.dat") {
  try {
    parse_deck(text, name);
  } catch (const InputError& e) {
    return e;
  }
  BOOST_FAIL("expected an InputError");
  throw;  // unreachable
}

InputError file_error(const std::string& name) {
  try {
    read_deck(fixture(name));
  } catch (const InputError& e) {
    return e;
  }
  BOOST_FAIL("expected an InputError from " + name);
  throw;
}

bool has(const InputError& e, const std::string& s) {
  return std::string(e.what()).find(s) != std::string::npos;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(fields)

BOOST_AUTO_TEST_CASE(explicit_and_implied_decimal_point) {
  BOOST_TEST(decode_f_field("     12.34", 2).value == 12.34);
  BOOST_TEST(decode_f_field("      1234", 2).value == 12.34);   // no point: last 2 digits
  BOOST_TEST(decode_f_field("         5", 2).value == 0.05);
  BOOST_TEST(decode_f_field("     -1234", 2).value == -12.34);
  BOOST_TEST(decode_f_field("    12.   ", 2).value == 12.0);    // trailing blanks after '.'
  BOOST_TEST(decode_f_field("1.5       ", 2).value == 1.5);     // left-justified with a point
  BOOST_TEST(decode_f_field("  - 1.5   ", 2).value == -1.5);
  BOOST_TEST(decode_f_field("     +.125", 2).value == 0.125);
}

BOOST_AUTO_TEST_CASE(blank_is_zero) {
  const DeckField f = decode_f_field("          ", 2);
  BOOST_TEST(f.ok);
  BOOST_TEST(f.blank);
  BOOST_TEST(f.value == 0.0);
  BOOST_TEST(!decode_f_field("       0.0", 2).blank);
  BOOST_TEST(decode_i_field("  ").blank);
  BOOST_TEST(decode_i_field("  ").value == 0.0);
}

BOOST_AUTO_TEST_CASE(exponents) {
  BOOST_TEST(decode_f_field("  1.5E-02", 2).value == 0.015);
  BOOST_TEST(decode_f_field("   1.5e+2", 2).value == 150.0);
  BOOST_TEST(decode_f_field("   1.5D+2", 2).value == 150.0);   // D exponent (double precision)
  BOOST_TEST(decode_f_field("    1.5-02", 2).value == 0.015);  // bare-sign exponent
  BOOST_TEST(decode_f_field("      15E1", 2).value == 1.5);    // implied point, then exponent
  BOOST_TEST(decode_f_field("  1.5E 2  ", 2).ok == false);      // "E 2  " is E0200 on the IBM
}

BOOST_AUTO_TEST_CASE(ambiguous_blanks_are_rejected) {
  const DeckField a = decode_f_field("12        ", 2);  // IBM: 12000000.00, blanks ignored: 0.12
  BOOST_TEST(!a.ok);
  BOOST_TEST(a.error.find("ambiguous") != std::string::npos);
  BOOST_TEST(!decode_f_field("    1 2.0 ", 2).ok);
  const DeckField i = decode_i_field("5 ");  // IBM: 50
  BOOST_TEST(!i.ok);
  BOOST_TEST(i.error.find("right-justify") != std::string::npos);
  BOOST_TEST(decode_i_field(" 5").value == 5.0);
  BOOST_TEST(decode_i_field("-1").value == -1.0);
}

BOOST_AUTO_TEST_CASE(garbage_is_rejected) {
  const DeckField o = decode_f_field("    1O.0  ", 2);
  BOOST_TEST(!o.ok);
  BOOST_TEST(o.error.find("letter 'O'") != std::string::npos);
  BOOST_TEST(!decode_f_field("     1.2.3", 2).ok);
  BOOST_TEST(!decode_f_field("         .", 2).ok);
  BOOST_TEST(!decode_f_field("         -", 2).ok);
  BOOST_TEST(!decode_f_field("    1.5E  ", 2).ok);
  BOOST_TEST(decode_f_field("\t     1.0", 2).error.find("tab") != std::string::npos);
  BOOST_TEST(!decode_i_field("1.").ok);
  BOOST_TEST(!decode_i_field(" A").ok);
  BOOST_TEST(!decode_i_field(" -").ok);
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(fixtures)

BOOST_AUTO_TEST_CASE(single_stage) {
  const Deck d = read_deck(fixture("single_stage.dat"));
  BOOST_TEST(d.cards == 55);
  BOOST_TEST(d.norol == 0);
  BOOST_TEST(d.ncout == 11);
  BOOST_TEST(d.niout == 1);
  BOOST_TEST(d.del1 == 0.01);
  BOOST_TEST(d.del2 == 0.002);
  BOOST_TEST(d.sguid == 10.0);
  BOOST_TEST(d.alto == 100.0);
  BOOST_TEST(d.location("UO").card == 5);  // card 5 is an empty line: UO = VO = WO = 0
  BOOST_TEST(d.wo == 0.0);
  BOOST_TEST(d.theto == 20.0);
  BOOST_TEST(d.cmq == -18.5);
  BOOST_TEST(d.sref == 0.041247);
  BOOST_TEST(d.nmach == 8);
  BOOST_TEST(d.mach.size() == 8u);
  BOOST_TEST(d.mach[3].amach == 1.15);
  BOOST_TEST(d.mach[3].cdot == 1.003);
  BOOST_TEST(d.mach[7].xcpt == 3.0617);
  BOOST_TEST(d.wtape == 9.30);
  BOOST_TEST(d.mtype == 1);
  BOOST_TEST(d.motors.at(0).ntthr == 23);
  BOOST_TEST(d.motors[0].tthr.size() == 23u);
  BOOST_TEST(d.motors[0].tthr[1] == 1304.3);
  BOOST_TEST(d.motors[0].tthrt[22] == 1.113);
  BOOST_TEST(d.motors[0].spimp == 203.0);
  BOOST_TEST(d.nkick == 1);
  BOOST_TEST(d.stages.at(0).nmot == 1);
  BOOST_TEST(d.stages[0].xprop == 2.7828);
  BOOST_TEST(d.stages[0].torql == 0.0015);
  BOOST_TEST(d.naltw == 0);
  BOOST_TEST(d.wind.empty());
  BOOST_TEST(d.nalta == 0);
  BOOST_TEST(d.nfin == 1);
  BOOST_TEST(d.location("TTHRT(3,1)").card == 27);
  BOOST_TEST(d.location("TTHR(3,1)").column == 11);
  BOOST_TEST(d.location("DIYZ").column == 61);
  BOOST_TEST(d.location("NFIN").card == 55);
}

BOOST_AUTO_TEST_CASE(multi_motor) {
  const Deck d = read_deck(fixture("multi_motor.dat"));  // labels in columns 73-80
  BOOST_TEST(d.cards == 47);
  BOOST_TEST(d.norol == -1);
  BOOST_TEST(d.tstop == 60.0);               // "      6000": implied decimal point
  BOOST_TEST(d.del2 == 0.002);               // "2.0E-3"
  BOOST_TEST(d.theto == 45.0);               // left-justified "45.0      "
  BOOST_TEST(d.po == 360.0);
  BOOST_TEST(d.fxcn == 1.0);                 // "+1.0"
  BOOST_TEST(d.nmach == 3);
  BOOST_TEST(d.diyz == 0.01);
  BOOST_TEST(d.wpld == 2.0);
  BOOST_TEST(d.mtype == 2);
  BOOST_TEST(d.motors.at(0).spimp == 203.0);  // "     20300"
  BOOST_TEST(d.motors.at(1).ntthr == 4);
  BOOST_TEST(d.motors[1].cthrt == 0.95);
  BOOST_TEST(d.nkick == 3);
  BOOST_TEST(d.stages.at(0).nmot == 1);
  BOOST_TEST(d.stages.at(1).nmot == 2);
  BOOST_TEST(d.stages.at(2).nmot == 3);
  BOOST_TEST(d.stages[0].tig == d.stages[1].tig);  // two stages ignite together
  BOOST_TEST(d.stages[2].tig == 2.5);
  BOOST_TEST(d.stages[2].ntype == 2);
  BOOST_TEST(d.stages[0].torql == 1.5e-3);   // "1.5D-3"
  BOOST_TEST(d.stages[1].athr == 5.0);
  BOOST_TEST(d.stages[1].pprop == 90.0);     // XEMPT, XPROP, REMPT, RPROP, PEMPT, PPROP order
  BOOST_TEST(d.stages[1].rempt == 0.1);
  BOOST_TEST(d.stages[1].xprop == 2.95);
  BOOST_TEST(d.naltw == 0);
  BOOST_TEST(d.nalta == -1);                 // <= 0: no rows follow
  BOOST_TEST(d.atmos.empty());
  BOOST_TEST(d.nfin == 2);
  BOOST_TEST(d.location("NMOT(3)").card == 41);
  BOOST_TEST(d.location("NMOT(3)").column == 3);
}

BOOST_AUTO_TEST_CASE(wind_atmos) {
  const Deck d = read_deck(fixture("wind_atmos.dat"));
  BOOST_TEST(d.cards == 35);
  BOOST_TEST(d.norol == 1);
  BOOST_TEST(d.ncout == -1);
  BOOST_TEST(d.sfrln == 2.0);
  BOOST_TEST(d.yio == -50.0);
  BOOST_TEST(d.naltw == 3);
  BOOST_TEST(d.wind.size() == 3u);
  BOOST_TEST(d.wind[1].altw == 1000.0);
  BOOST_TEST(d.wind[1].wiya == 5.0);
  BOOST_TEST(d.wind[2].wiza == -1.0);
  BOOST_TEST(d.nalta == 2);
  BOOST_TEST(d.atmos.size() == 2u);
  BOOST_TEST(d.atmos[1].alta == 10000.0);
  BOOST_TEST(d.atmos[1].tmpr == -3.0);
  BOOST_TEST(d.atmos[0].pres == -1.5);
  BOOST_TEST(d.nfin == 3);
  BOOST_TEST(d.location("PRES(2)").card == 34);
}

BOOST_AUTO_TEST_CASE(crlf_and_trailing_blank_lines) {
  const std::vector<std::string> v = lines_of("single_stage.dat");
  const Deck d = parse_deck(join(v, "\r\n") + "\r\n   \n", "crlf.dat");
  BOOST_TEST(d.cards == 55);
  BOOST_TEST(d.motors[0].tthr[22] == 0.0);
  BOOST_TEST(d.nfin == 1);
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(bad_decks)

BOOST_AUTO_TEST_CASE(missing_card_at_the_end) {
  const InputError e = file_error("bad_missing_card.dat");
  BOOST_TEST(e.line() == 55);
  BOOST_TEST(e.key() == "NFIN");
  BOOST_TEST(has(e, "card 55"));
  BOOST_TEST(has(e, "missing"));
}

BOOST_AUTO_TEST_CASE(missing_card_inside_a_table) {
  std::vector<std::string> v = lines_of("single_stage.dat");
  v.resize(30);  // cards 25..47 are thrust rows 1..23: card 31 is row 7
  const InputError e = parse_error(join(v));
  BOOST_TEST(e.line() == 31);
  BOOST_TEST(e.key() == "TTHRT(7,1)");
}

BOOST_AUTO_TEST_CASE(letter_in_a_numeric_field) {
  const InputError e = file_error("bad_letter.dat");
  BOOST_TEST(e.line() == 27);
  BOOST_TEST(e.column() == 11);
  BOOST_TEST(e.key() == "TTHR(3,1)");
  BOOST_TEST(has(e, "card 27"));
  BOOST_TEST(has(e, "columns 11-20"));
  BOOST_TEST(has(e, "14O0.0"));
  BOOST_TEST(has(e, "F10.2"));
}

BOOST_AUTO_TEST_CASE(count_over_the_maximum) {
  const InputError e = file_error("bad_count_max.dat");
  BOOST_TEST(e.line() == 11);
  BOOST_TEST(e.column() == 1);
  BOOST_TEST(e.key() == "NMACH");
  BOOST_TEST(has(e, "columns 1-2"));
  BOOST_TEST(has(e, "NMACH = 21"));
  BOOST_TEST(has(e, "2 to 20"));
}

BOOST_AUTO_TEST_CASE(ntype_out_of_range) {
  const InputError e = file_error("bad_ntype.dat");
  BOOST_TEST(e.line() == 41);
  BOOST_TEST(e.key() == "NTYPE(3)");
  BOOST_TEST(has(e, "card 41"));
  BOOST_TEST(has(e, "columns 1-2"));
  BOOST_TEST(has(e, "NTYPE(3) = 3"));
  BOOST_TEST(has(e, "1 to 2"));
}

BOOST_AUTO_TEST_CASE(other_counts) {
  std::vector<std::string> v = lines_of("single_stage.dat");
  auto with = [&](int card, const std::string& text) {
    std::vector<std::string> w = v;
    w.at(card - 1) = text;
    return parse_error(join(w));
  };
  const InputError blank = with(48, "");  // NKICK blank = 0
  BOOST_TEST(blank.key() == "NKICK");
  BOOST_TEST(has(blank, "blank field = 0"));
  const InputError nmot = with(49, " 1 4");
  BOOST_TEST(nmot.key() == "NMOT(1)");
  BOOST_TEST(nmot.column() == 3);
  BOOST_TEST(has(nmot, "columns 3-4"));
  BOOST_TEST(with(22, " 6").key() == "MTYPE");
  BOOST_TEST(with(24, " 1").key() == "NTTHR(1)");  // one point: no segment to interpolate
  BOOST_TEST(with(11, " 1").key() == "NMACH");      // likewise
  const InputError left = with(11, "8");            // "8 " in I2 is 80 on the IBM
  BOOST_TEST(left.key() == "NMACH");
  BOOST_TEST(has(left, "ambiguous"));
  BOOST_TEST(with(1, " 2 0 0").key() == "NOROL");
}

BOOST_AUTO_TEST_CASE(extra_card_after_nfin) {
  const InputError e = parse_error(join(lines_of("single_stage.dat")) + "\n 1\n");
  BOOST_TEST(e.line() == 57);
  BOOST_TEST(has(e, "card 57"));
}

BOOST_AUTO_TEST_CASE(unreadable_file) {
  BOOST_CHECK_THROW(read_deck(fixture("no_such_deck.dat")), InputError);
}

BOOST_AUTO_TEST_SUITE_END()

// balsim — the 1983 BALSIM card-image input deck (DRES SM 1081, Appendix 1, A1.2 items 1–23
// for the card order, items 1–80 for the meaning; subroutine INPUT of listing A1.5 for how the
// cards are really read). docs/deck-format.md has the card table and every reading decided.
//
// Two layers:
//   parse_deck / read_deck  card images → Deck, raw values in DECK units (ft, lb, deg, per deg),
//                           exactly as read; checks only what the card structure needs
//                           (every card present, every field numeric, counts within limits).
//   deck_to_vehicle         Deck → SI Vehicle (exact conversion factors), then validate().
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "balsim/io/source_map.hpp"
#include "balsim/model/vehicle.hpp"

namespace balsim {

/// Where a deck variable came from: card number (= line of the file, 1-based) and the first
/// column of its field (1-based).
struct DeckLocation {
  int card = 0;
  int column = 0;
  int width = 0;  ///< columns of the field (10 for F10.2, 2 for I2)
};

struct DeckMachRow {    // A1.2 item 12 (one card per Mach number)
  double amach = 0, cdot = 0, cnat = 0 /*1/deg*/, xcpt = 0 /*ft*/;
};

struct DeckMotorType {  // A1.2 item 16 (one real card, one 7I2 card, NTTHR rows)
  double wte = 0 /*lb*/, wtpr = 0 /*lb*/, spimp = 0 /*s*/, cthr = 0, cthrt = 0;
  int ntthr = 0;
  std::vector<double> tthrt;  ///< TTHRT(J,I) [s]
  std::vector<double> tthr;   ///< TTHR(J,I) [lbf per motor]
};

struct DeckStage {      // A1.2 item 18 (one 7I2 card, three real cards)
  int ntype = 0;        ///< 1-based motor type, as in the deck
  int nmot = 0;
  double tig = 0, xthr = 0, rthr = 0, pthr = 0, dthr = 0, athr = 0;        // s, ft, ft, deg, deg, deg
  double xempt = 0, xprop = 0, rempt = 0, rprop = 0, pempt = 0, pprop = 0; // card order (ft, deg)
  double torql = 0 /*ft*/, tccd = 0, tccl = 0, tccp = 0;
};

struct DeckWindRow {    // A1.2 item 20
  double altw = 0 /*ft ASL*/, wixa = 0, wiya = 0, wiza = 0 /*fps, F_I*/;
};

struct DeckAtmosRow {   // A1.2 item 22
  double alta = 0 /*ft ASL*/, tmpr = 0, pres = 0;  ///< % deviations (NALTA = 1: see docs)
};

/// The deck exactly as read, in deck units. Counts are the integers as punched; the row
/// vectors hold what was read (for NALTW ≤ 0 / NALTA ≤ 0 the vectors are empty).
struct Deck {
  std::string source;  ///< file name (or the name given to parse_deck)
  int cards = 0;       ///< cards read, up to and including the NFIN card

  int norol = 0, ncout = 0, niout = 0;                                   // card 1
  double del1 = 0, del2 = 0, tstop = 0, altst = 0, delpt = 0;            // card 2
  double sguid = 0, sfrln = 0;                                           // card 3
  double xio = 0, yio = 0, alto = 0;                                     // card 4
  double uo = 0, vo = 0, wo = 0;                                         // card 5
  double theto = 0, psio = 0, phio = 0;                                  // card 6
  double po = 0, qo = 0, ro = 0;                                         // card 7
  double clp = 0, cmq = 0, clda = 0, deltf = 0, b = 0, sref = 0;         // card 8
  double clfin = 0, ddfin = 0, cpfin = 0, phfin = 0, fifac = 0;          // card 9
  double dxcp = 0, fxcn = 0, fxcd = 0;                                   // card 10
  int nmach = 0;
  std::vector<DeckMachRow> mach;
  double wtape = 0, xcgtp = 0, rcgtp = 0, pcgtp = 0, xixtp = 0, xiytp = 0, diyz = 0;
  double wpld = 0, xcgpl = 0, rcgpl = 0, pcgpl = 0;
  int mtype = 0;
  std::vector<DeckMotorType> motors;
  int nkick = 0;
  std::vector<DeckStage> stages;
  int naltw = 0;
  std::vector<DeckWindRow> wind;
  int nalta = 0;
  std::vector<DeckAtmosRow> atmos;
  int nfin = 0;

  /// Location of every variable read, keyed by its A1.2 name with 1-based indices as the
  /// listing writes them: "DEL1", "AMACH(3)", "NTTHR(2)", "TTHRT(3,2)" (J,I), "NTYPE(1)".
  std::map<std::string, DeckLocation> where;

  /// Location of a variable; throws std::out_of_range for a name that was not read.
  const DeckLocation& location(const std::string& key) const { return where.at(key); }
};

/// Limits of the listing's arrays (A1.2 items 29, 45, 49, 54, 56, 71, 76, 80).
inline constexpr int kDeckMaxMach = 20, kDeckMaxMotorTypes = 5, kDeckMaxThrustPoints = 100,
                     kDeckMaxStages = 10, kDeckMaxMotorsPerStage = 3, kDeckMaxWind = 100,
                     kDeckMaxAtmos = 100, kDeckMaxCases = 100;

/// Reads a deck file. Throws InputError (file, card, column, A1.2 name, problem).
Deck read_deck(const std::string& path);

/// Parses deck text; `source_name` is used in messages and as Deck::source.
Deck parse_deck(const std::string& text, const std::string& source_name);

/// Converts to an SI Vehicle (named after the stem of deck.source) and validates it.
/// Throws InputError: deck-located for deck-level problems, validate()'s key path otherwise.
Vehicle deck_to_vehicle(const Deck& deck);

/// Where each Vehicle key of deck_to_vehicle(deck) came from: "launch.elevation_deg" → THETO
/// (card, columns). Errors located by it read "deck.dat:6:1: THETO: card 6, columns 1-10: …".
SourceMap deck_source_map(const Deck& deck);

/// A block of "# " comment lines recording the deck, its card count, NOROL/NCOUT/NFIN, the
/// deck items not carried into the Vehicle and the conversion factors (for an imported YAML).
std::string deck_provenance_comment(const Deck& deck, const std::string& path);

/// One decoded fixed-width field (exposed for tests and for tools that echo card images).
struct DeckField {
  bool ok = false;
  bool blank = false;  ///< the whole field is blank (reads as 0)
  double value = 0;    ///< the value (an integer for I fields)
  std::string error;   ///< why it is not a number (when !ok)
};

/// FORTRAN Fw.d input editing of one field's text (the field's columns, blanks included):
/// an explicit decimal point is taken as written; without one the last `fraction_digits`
/// digits are the fraction ("1234" = 12.34 for d = 2); exponent E, D, or a bare sign
/// ("1.5E-2", "1.5D-2", "1.5-2"); blank = 0. A field whose value would differ between the
/// IBM rule "embedded/trailing blanks are zeros" and the rule "blanks are ignored" is
/// rejected as ambiguous ("12  " in F10.2 is 1200.00 on the IBM 3033, 0.12 elsewhere).
DeckField decode_f_field(std::string_view text, int fraction_digits);

/// FORTRAN Iw input editing: optional sign and digits, blank = 0; the same ambiguity rule
/// ("1 " in I2 is 10 on the IBM 3033 and 1 with blanks ignored: rejected).
DeckField decode_i_field(std::string_view text);

}  // namespace balsim

// balsim fuzz targets — shared: what a reader may do with any input. Returning normally or
// throwing balsim::InputError (exit 2 in the CLI) is correct; any other exception is a
// finding (it would be exit 1 without a location), and so is every crash, sanitizer report,
// timeout or memory blow-up libFuzzer detects.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "balsim/error.hpp"

namespace balsim::fuzz {

template <class F>
void expect_input_error_only(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz finding: exception other than InputError: %s\n", e.what());
    std::abort();
  }
}

}  // namespace balsim::fuzz

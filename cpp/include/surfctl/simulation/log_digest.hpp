#pragma once
// logDigest: one 64-bit FNV-1a hash of everything a run decided — every log column but the
// wall clock (controller_us), every event with all its fields, and how the run ended. Two runs
// with the same digest logged the same bits. tests/cpp/simulation/test_golden_digest.cpp and
// tests/python/test_golden_digest.py pin the paper run's value (tests/data/paper_log_digest.txt):
// a change that is meant to keep behaviour keeps it, one that changes behaviour updates the
// stored value in the same commit and says why.
#include <cstdint>
#include <string>

#include "surfctl/simulation/simulation.hpp"

namespace surfctl {

struct LogDigest {
  std::uint64_t hash = 0;
  int rows = 0;
  int events = 0;
  /// "4893f7a8e2285a0c rows=10363 events=22": the form of tests/data/paper_log_digest.txt.
  std::string toString() const;
};

LogDigest logDigest(const Simulation& sim);

}  // namespace surfctl

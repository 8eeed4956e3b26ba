#pragma once
// Scenes of one to a few grains gain nothing from threads, and on a loaded machine every OpenMP
// barrier of a step can wait a scheduler time slice for a descheduled worker. Suites of such
// scenes run on one thread; tests about threads set their counts explicitly.
#include "kernel/parallel.hpp"

#include <gtest/gtest.h>

namespace mcdem::support {

class SerialEnvironment : public ::testing::Environment {
public:
  void SetUp() override { set_thread_count(1); }
};

} // namespace mcdem::support

#include "support/serial_environment.hpp"

namespace {
[[maybe_unused]] const auto* const serial_environment =
    ::testing::AddGlobalTestEnvironment(new mcdem::support::SerialEnvironment);
} // namespace

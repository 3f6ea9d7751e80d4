#pragma once
#include <string>

#include "vilog/measurements/measurement.h"

namespace vilog::sim::test {

/// Appends a byte-exact serialisation of a measurement (sensor name, payload fields) to `out`.
void appendBytes(const Measurement& m, std::string& out);

}  // namespace vilog::sim::test

#pragma once
#include <string>

namespace vilog::kernel {

/// A double as the shortest decimal text that reads back to the same double (std::to_chars:
/// "0.5", "1e-05", "1403715523.912"), so the CSV tables and summary.json lose nothing and stay
/// deterministic. Non-finite values give "nan", "inf" and "-inf" (what pandas and numpy read).
/// Time stamps never go through this: they are written with vilog::formatSeconds.
std::string formatReal(double value);

}  // namespace vilog::kernel

#pragma once
// A list entry's `when:` condition, evaluated after ${...} substitution
// (src/scene/parameters.hpp): true, false, or A op B with op one of == != < <= > >=
// (numbers compare as numbers, == and != compare text otherwise).
#include <string>

namespace cosim::app {

// Throws ExpressionError (src/scene/parameters.hpp) when malformed.
bool evaluate_condition(const std::string& text);

}  // namespace cosim::app

#pragma once
// A factor of an experiment and the coding between natural units and the coded scale -1..+1.
//
// Linear scale:  x = (2 v - (high + low)) / (high - low)
// Log scale:     x = (2 ln v - (ln high + ln low)) / (ln high - ln low)
// The log scale is for factors that span decades (bond stiffness, strength ranges): equal coded
// steps are equal ratios, and the design's centre point is the geometric mean sqrt(low * high).
#include <string>
#include <vector>

namespace bpmcal::doe {

enum class Scale { linear, log };

struct Factor {
  std::string name;   // identifier used in column headers
  double low = -1.0;  // natural value at coded -1 (units: `units`)
  double high = 1.0;  // natural value at coded +1 (units: `units`)
  std::string units;  // free text, e.g. "Pa", "mm"; empty for dimensionless
  Scale scale = Scale::linear;
  int levels = 2;     // number of levels for a general full factorial (>= 2)
};

double to_coded(const Factor& f, double natural);
double to_natural(const Factor& f, double coded);
// d(natural)/d(coded) at a natural value: (high - low) / 2, or v (ln high - ln low) / 2 on the
// log scale (for carrying a coded standard error or shift into natural units).
double natural_per_coded(const Factor& f, double natural);

// Throws std::invalid_argument naming the rule broken (low < high, log needs low > 0, ...).
void validate(const Factor& f);

const char* scale_name(Scale s);

// Letters used for factors in words and alias chains: A, B, ..., H, J, ... (I is the identity
// of the defining relation, so it is skipped as in Box, Hunter & Hunter). 25 letters at most.
char factor_letter(int index);
int factor_index(char letter);  // -1 when the letter names no factor slot
constexpr int max_lettered_factors = 25;

}  // namespace bpmcal::doe

#include "doe/model_terms.hpp"

#include <algorithm>

#include "doe/factor.hpp"

namespace bpmcal::doe {

std::string term_label(const Term& t) {
  std::string s;
  for (std::size_t j = 0; j < t.power.size(); ++j) {
    if (t.power[j] == 0) continue;
    s += factor_letter(static_cast<int>(j));
    if (t.power[j] > 1) {
      s += '^';
      s += std::to_string(t.power[j]);
    }
  }
  return s.empty() ? "1" : s;
}

int term_order(const Term& t) {
  int o = 0;
  for (int p : t.power) o += p;
  return o;
}

bool is_product_term(const Term& t) {
  return std::all_of(t.power.begin(), t.power.end(), [](int p) { return p <= 1; });
}

Eigen::VectorXd term_column(const Term& t, const Eigen::MatrixXd& x) {
  Eigen::VectorXd c = Eigen::VectorXd::Ones(x.rows());
  for (std::size_t j = 0; j < t.power.size(); ++j)
    for (int p = 0; p < t.power[j]; ++p) c.array() *= x.col(static_cast<Eigen::Index>(j)).array();
  return c;
}

Term main_effect(int k, int j) {
  Term t{std::vector<int>(static_cast<std::size_t>(k), 0)};
  t.power[static_cast<std::size_t>(j)] = 1;
  return t;
}

Term interaction(int k, int i, int j) {
  Term t = main_effect(k, i);
  t.power[static_cast<std::size_t>(j)] = 1;
  return t;
}

Term square(int k, int j) {
  Term t{std::vector<int>(static_cast<std::size_t>(k), 0)};
  t.power[static_cast<std::size_t>(j)] = 2;
  return t;
}

const char* model_kind_name(ModelKind m) {
  switch (m) {
    case ModelKind::automatic: return "auto";
    case ModelKind::linear: return "linear";
    case ModelKind::interactions: return "interactions";
    case ModelKind::quadratic: return "quadratic";
    case ModelKind::full: return "full";
  }
  return "auto";
}

std::vector<Term> candidate_terms(int k, ModelKind m, const std::vector<bool>& square_ok, int max_order) {
  std::vector<Term> out;
  if (m == ModelKind::full) {
    // All products of up to max_order factors, by order, then in the order A, B, AB-first
    // lexicographic on the letters (AB, AC, ..., BC, ...).
    std::vector<std::vector<int>> by_order(static_cast<std::size_t>(k) + 1);
    for (std::uint32_t mask = 1; mask < (1u << k); ++mask) {
      const int o = __builtin_popcount(mask);
      if (o > max_order) continue;
      Term t{std::vector<int>(static_cast<std::size_t>(k), 0)};
      for (int j = 0; j < k; ++j) t.power[static_cast<std::size_t>(j)] = (mask >> j) & 1u;
      out.push_back(t);
    }
    std::stable_sort(out.begin(), out.end(), [](const Term& a, const Term& b) {
      if (term_order(a) != term_order(b)) return term_order(a) < term_order(b);
      return std::lexicographical_compare(b.power.begin(), b.power.end(), a.power.begin(), a.power.end());
    });
    return out;
  }
  for (int j = 0; j < k; ++j) out.push_back(main_effect(k, j));
  if (m == ModelKind::interactions || m == ModelKind::quadratic)
    for (int i = 0; i < k; ++i)
      for (int j = i + 1; j < k; ++j) out.push_back(interaction(k, i, j));
  if (m == ModelKind::quadratic)
    for (int j = 0; j < k; ++j)
      if (square_ok.empty() || square_ok[static_cast<std::size_t>(j)]) out.push_back(square(k, j));
  return out;
}

}  // namespace bpmcal::doe

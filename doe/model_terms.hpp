#pragma once
// Polynomial model terms in coded factors: a term is a product of factor powers, written with
// the factor letters ("A", "AB", "ABC", "A^2"). Two-level effects are the products with powers
// 0/1; a second-order model adds the squares.
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace bpmcal::doe {

struct Term {
  std::vector<int> power;  // exponent of each factor (size k)
};

std::string term_label(const Term& t);
int term_order(const Term& t);
bool is_product_term(const Term& t);  // every power 0 or 1
Eigen::VectorXd term_column(const Term& t, const Eigen::MatrixXd& coded);
Term main_effect(int k, int j);
Term interaction(int k, int i, int j);
Term square(int k, int j);

enum class ModelKind { automatic, linear, interactions, quadratic, full };
const char* model_kind_name(ModelKind m);

// Candidate terms, lowest order first:
//   linear: A, B, ...; interactions: + AB, AC, ...; quadratic: + A^2, ... (only for factors
//   listed in `square_ok`, i.e. with three or more levels); full: every product up to
//   `max_order` factors (two-level designs).
std::vector<Term> candidate_terms(int k, ModelKind m, const std::vector<bool>& square_ok, int max_order);

}  // namespace bpmcal::doe

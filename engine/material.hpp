#pragma once
// Materials and the per-pair interaction table (thesis Table 6 defaults), and the constants of
// the Hertz–Mindlin law precomputed once per material pair so that the contact kernel only
// looks them up (no per-contact division by moduli, no logarithms).
#include <cstdint>
#include <string>
#include <vector>

namespace bpmcal::engine {

struct Material {
  std::string name = "rock";
  double density = 2630.0;        // solid density (kg/m^3), thesis Table 6 rock
  double shear_modulus = 5.571e8; // G (Pa), thesis Table 6 rock
  double poisson = 0.35;          // nu (-), thesis Table 6 rock

  double youngs_modulus() const { return 2.0 * shear_modulus * (1.0 + poisson); }  // E = 2G(1+nu)

  static Material rock() { return {}; }
  static Material steel() { return {"steel", 7800.0, 7.0e10, 0.3}; }  // thesis Table 6 steel
};

// What happens when two materials touch.
struct Interaction {
  double friction = 0.5;           // coefficient of static friction mu_s (-), Table 6 rock-rock
  double restitution = 0.2;        // coefficient of restitution e, 0 < e <= 1 (-), Table 6
  double rolling_friction = 0.001; // coefficient of rolling friction mu_r (-), Table 6
  // Non-adhesive contact: the total normal force is clamped at zero, so the viscous damping of
  // Eq. 3 cannot pull separating surfaces together (as LIGGGHTS's limitForce). Applied to
  // particle-wall contacts; off by default, which is Eq. 3 as EDEM documents it.
  bool no_tension = false;

  static Interaction rock_rock() { return {}; }
  static Interaction rock_steel() { return {0.7, 0.25, 0.001}; }  // thesis Table 6 rock-steel
};

// Per material pair, what the Hertz–Mindlin kernel needs.
struct PairConstants {
  double e_star = 0;        // equivalent Young's modulus E* (Pa), thesis Eq. 4
  double g_star = 0;        // equivalent shear modulus G* (Pa): 1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j
  double damping = 0;       // -2 sqrt(5/6) beta >= 0 (-), beta from thesis Eq. 7
  double damping_n = 0;     // damping sqrt(2 E*) (sqrt(Pa)): c_n = damping_n sqrt(m* sqrt(R* dn))
  double damping_t = 0;     // damping sqrt(8 G*) (sqrt(Pa)): c_t = damping_t sqrt(m* sqrt(R* dn))
  double friction = 0;      // mu_s (-)
  double rolling = 0;       // mu_r (-)
  bool no_tension = false;  // Interaction::no_tension
};

// Damping ratio beta of thesis Eq. 7 for restitution e in (0, 1]; beta <= 0.
double hertz_mindlin_beta(double restitution);

// Materials indexed 0..n-1 and a symmetric n x n interaction table.
class MaterialTable {
public:
  MaterialTable();  // rock (0) and steel (1) with Table 6 interactions

  std::uint32_t add(const Material& m, const Interaction& with_self);  // returns its index
  void set_interaction(std::uint32_t a, std::uint32_t b, const Interaction& in);
  void clear();

  std::size_t size() const { return materials_.size(); }
  const Material& material(std::uint32_t i) const { return materials_[i]; }
  const Interaction& interaction(std::uint32_t a, std::uint32_t b) const {
    return interactions_[a * size() + b];
  }
  // Index by name, or -1.
  long find(const std::string& name) const;

  // Precomputed constants, row-major [a * size() + b].
  const PairConstants& pair(std::uint32_t a, std::uint32_t b) const {
    return pairs_[a * size() + b];
  }
  const std::vector<PairConstants>& pair_table() const { return pairs_; }

private:
  void rebuild_pairs();
  std::vector<Material> materials_;
  std::vector<Interaction> interactions_;
  std::vector<PairConstants> pairs_;
};

}  // namespace bpmcal::engine

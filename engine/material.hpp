#pragma once
// Materials and the per-pair interaction table (thesis Table 6 defaults), and the constants of
// the Hertz–Mindlin law precomputed once per material pair so that the contact kernel only
// looks them up (no per-contact division by moduli, no logarithms).
#include <cstdint>
#include <map>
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

// How the damping coefficient follows from the restitution when no_tension clamps the normal
// force (see Interaction::no_tension).
enum class ClampedDamping : std::uint8_t {
  // thesis Eq. 7's beta, as without the clamp. Eq. 7 is exact only while the damping may pull:
  // clamped, a free Hertz impact rebounds faster (e = 0.5 gives 0.550, e = 0 gives 0.135).
  eq7,
  // The damping factor that makes a clamped free Hertz impact rebound at exactly `restitution`,
  // solved once per material pair (the impact is scale-free, so one factor serves every speed
  // and size; Thornton et al. 2013 fit the same curve by a polynomial). Needs e >= 0.01.
  restitution,
};

// The lever arm of the contact forces about each centre, and the distance at which the spin
// enters the relative velocity at the contact point.
enum class LeverArm : std::uint8_t {
  contact_point,  // r - dn/2: to the middle of the overlap, where the force acts (EDEM)
  radius,         // r: the rigid-body arm that Chung & Ooi 2011's analytic solutions assume
};

// What happens when two materials touch.
struct Interaction {
  double friction = 0.5;           // coefficient of static friction mu_s (-), Table 6 rock-rock
  double restitution = 0.2;        // coefficient of restitution e, 0 <= e <= 1 (-), Table 6
  double rolling_friction = 0.001; // coefficient of rolling friction mu_r (-), Table 6
  // Non-adhesive contact: the total normal force (Eq. 2 + Eq. 3) is clamped at zero, so the
  // viscous damping cannot pull separating surfaces together (LAMMPS granular limit_damping,
  // LIGGGHTS limitForce), and the Coulomb cap mu_s F_n uses the force actually applied. Off by
  // default: Eq. 3 as EDEM documents it, the law the thesis calibrated with. With the pull
  // allowed the cap still reads mu_s max(F_n, 0), so over an impact the friction impulse
  // exceeds mu_s x the net normal impulse (by 3.4 % at e = 0.5).
  bool no_tension = false;
  ClampedDamping clamped_damping = ClampedDamping::eq7;  // used only with no_tension
  LeverArm lever_arm = LeverArm::contact_point;

  static Interaction rock_rock() { return {}; }
  static Interaction rock_steel() { return {0.7, 0.25, 0.001}; }  // thesis Table 6 rock-steel
};

// The smallest restitution ClampedDamping::restitution accepts (-): the factor it needs grows as
// 1/sqrt(e) (8.78 at e = 0.01, nearly five times Eq. 3's largest, 2 sqrt(5/6) = 1.83 at e = 0),
// and below that an explicit step at the usual fraction of the Rayleigh step no longer resolves
// the over-damped contact.
inline constexpr double kMinClampedRestitution = 0.01;

// Empty if `in` is usable, else a one-line message naming the field, its value and the rule.
std::string validate(const Interaction& in);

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
  // The lever arm is r - lever dn (m): 0.5 for LeverArm::contact_point, 0 for radius (both
  // exact in binary, so the default arm r - 0.5 dn is the same rounding as before).
  double lever = 0.5;       // (-)
};

// Damping ratio beta of thesis Eq. 7 for restitution e in [0, 1]; beta <= 0. At e = 0 it is
// the limit -1 (critical damping: with the pull allowed the sphere comes to rest at zero
// overlap, approached without end, so nothing rebounds).
double hertz_mindlin_beta(double restitution);

// The damping factor D (-2 sqrt(5/6) beta in Eq. 3's form F_d = -D sqrt(S_n m*) v_n) for which a
// free Hertz impact whose total normal force is clamped at zero rebounds at restitution e, for
// e in [kMinClampedRestitution, 1]; D = 0 at e = 1.
double clamped_damping_factor(double restitution);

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
  std::map<double, double> clamped_factors_;  // restitution -> clamped_damping_factor, solved once
};

}  // namespace bpmcal::engine

#pragma once
// The energy budget of a mélange state (docs/melange.md "Energy budget"):
// what is stored, what moves, and the rates at which the prescribed
// elements work on the mélange and its dissipative forces take energy out,
// from the DEM's state between steps (Melange::state()). A diagnostic, not
// part of the step: the DEM never evaluates it.
//
// Over a run, with W_in the work of the prescribed elements (their force
// times their displacement),
//   W_in = dE_kinetic + dE_stored + int D dt + sum (E_f + E_o + E_r + E_b - E_k) + residual,
// D the dissipation powers at the states; per step, E_f Coulomb friction,
// E_o the springs of contacts that opened, E_r maxwell relaxation, E_b the
// bonds that broke, E_k the energy the tangential law creates as its
// stiffness follows the overlap (melange/laws/energy.hpp); the residual is
// the integration error.
#include <cstddef>
#include <cstdint>

#include "melange/dem.hpp"

namespace fjord::melange {

struct EnergyTerms {
    // Energies [J].
    double kinetic_J = 0;              // free elements, translation + rotation
    double contact_normal_J = 0;       // Hertz potential of the overlaps
    double contact_tangential_J = 0;   // tangential springs
    double bond_J = 0;                 // intact bonds' stored loads
    // Powers [W].
    double prescribed_W = 0;           // work rate of terminus and calving elements on the rest (in)
    double contact_normal_damping_W = 0;
    double contact_tangential_damping_W = 0;  // dashpots of sticking contacts
    double drag_W = 0;                        // ocean drag (negative where a current drives the elements)
    double bond_dashpot_W = 0;                // kelvin_voigt bonds
    std::size_t contacts = 0, sliding = 0, bonds = 0;

    double stored_J() const { return contact_normal_J + contact_tangential_J + bond_J; }
    double dissipation_W() const {
        return contact_normal_damping_W + contact_tangential_damping_W + drag_W + bond_dashpot_W;
    }
};

// The terms of a state, with the parameters the DEM ran with. The forces the
// powers take are those of the state's last step (its half-step velocities;
// the synchronous ones if it has none, as after construction).
EnergyTerms energy_terms(const MelangeState& state, const DemParams& params);

// What one step took that is no rate at a state (laws/energy.hpp) [J].
struct StepEnergy {
    double friction_J = 0, opened_J = 0, bond_relaxation_J = 0, bond_broken_J = 0;
    double created_J = 0;  // E_k
    double dissipated_J() const { return friction_J + opened_J + bond_relaxation_J + bond_broken_J; }
};

// The step from `before` to `after`, one step of before.dt_s apart, with the
// same elements at the same indices (std::invalid_argument otherwise).
StepEnergy step_energy(const MelangeState& before, const MelangeState& after, const DemParams& params);

// A budget integrated over the states of a run. add(before, now): `now` a
// later state, `before` the state one step before it. Audited at every step
// (before = the last state added), the budget sums each step's StepEnergy
// and integrates the powers by the trapezoidal rule; audited on samples
// further apart, it integrates the StepEnergy of the sampled steps as rates
// (E / dt) by the same rule, which is exact only as far as they vary
// linearly between samples.
class EnergyBudget {
public:
    EnergyBudget(const MelangeState& start, const DemParams& params);
    void add(const MelangeState& before, const MelangeState& now);

    double work_in_J() const { return work_in_J_; }  // integral of prescribed_W
    double dissipated_J() const { return dissipated_J_ + steps_.dissipated_J(); }
    double created_J() const { return steps_.created_J; }
    const StepEnergy& step_sums() const { return steps_; }  // sums (or integrals) of the StepEnergy terms
    double contact_damping_J() const { return contact_damping_J_; }  // normal and tangential dashpots
    double drag_J() const { return drag_J_; }
    double delta_kinetic_J() const { return last_.kinetic_J - start_.kinetic_J; }
    double delta_stored_J() const { return last_.stored_J() - start_.stored_J(); }
    // W_in - (dE_kinetic + dE_stored + dissipated - created), for a given W_in.
    double residual_J(double work_in_J) const {
        return work_in_J - (delta_kinetic_J() + delta_stored_J() + dissipated_J() - created_J());
    }
    const EnergyTerms& start() const { return start_; }
    const EnergyTerms& last() const { return last_; }
    double time_s() const { return time_s_; }

private:
    DemParams params_;
    EnergyTerms start_, last_;
    StepEnergy steps_, last_rate_;  // last_rate_: the last sampled step's terms per second
    bool has_rate_ = false;
    double time_s_;
    double work_in_J_ = 0, dissipated_J_ = 0, contact_damping_J_ = 0, drag_J_ = 0;
};

}  // namespace fjord::melange

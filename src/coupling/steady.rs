//! Steady aerodynamic section loads on the structure (paper Eq. 20, F_T): the lift of Glauert's
//! momentum theory (Eq. 11) acting normal to the resultant velocity at the quarter chord, as
//! consistent nodal loads on the elastic axis.

use super::strip::{interpolate_directions, station_value, strip_weight, Strip, TipBehaviour};
use crate::aero::momentum::MomentumSolution;
use crate::structure::assembly::distributed_load;
use crate::structure::model::BladeModel;
use nalgebra::{DVector, Vector3};

/// Load vector of the steady lift per unit radius L′(r) = ½ρW²cC_L (from `solution`, one blade),
/// directed along the strip normal, with its moment L′(x_ea − ¼)c about the radius (nose up
/// positive) carried by the elastic axis. Per unit axis length the loads are scaled by cos Λ_e.
pub fn steady_load_vector(model: &BladeModel, strips: &[Strip], solution: &MomentumSolution) -> DVector<f64> {
    let tip = model.node_radius.last().copied().unwrap_or(0.0);
    let first = solution.stations.first().map_or(f64::INFINITY, |s| s.radius);
    // No lift inboard of the first station (the momentum solution starts there).
    let lift_at = |r: f64| if r < first { 0.0 } else { station_value(solution, r, |s| s.lift_per_length, TipBehaviour::ToZeroAt(tip)) };
    distributed_load(model, |k, gi| {
        let el = &model.elements[k];
        let g = &el.gauss[gi];
        let w = strip_weight(model, k, g);
        let s = interpolate_directions(&strips[k], &strips[k + 1], w);
        let lift = lift_at(g.radius);
        let per_axis = el.sweep.cos();
        let force = el.frame * (s.normal * (lift * per_axis));
        let moment = Vector3::new(lift * (s.elastic_axis - 0.25) * g.chord * per_axis, 0.0, 0.0);
        let m_phi = (el.frame * moment)[0];
        [force[0], force[1], force[2], m_phi]
    })
}

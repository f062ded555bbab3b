//! Tooth counts and mesh frequencies: the contacts a train declares with `teeth: ZA -> ZB`.
//!
//! A tooth of gear A passes the contact once per `1/z_A` of a turn of A relative to the body
//! carrying the axes (the frame, a housing, a planet carrier), so the mesh frequency is
//!
//! ```text
//! ω_mesh = z_A · |Ω_A − Ω_H|   (rad/s; f_mesh = ω_mesh / 2π in Hz)
//! ```
//!
//! and either gear gives the same value (z_A/z_B = r_A/r_B). For a planetary set the sun's
//! teeth pass the sun–planet contacts at z_s·|Ω_s − Ω_c| and the ring's the ring–planet
//! contacts at z_r·|Ω_r − Ω_c|; rolling, (r_s + r_r)·Ω_c = r_s·Ω_s + r_r·Ω_r, makes both
//! equal: one mesh frequency per set. With the ring fixed and the sun driving (ratio
//! G = 1 + z_r/z_s), Ω_c = Ω_s/G and the mesh order per sun revolution is z_s·(1 − 1/G).

use super::variant::Model;

/// What kind of toothed contact a [`ToothedMesh`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ToothedKind {
    /// A gear pair (`mesh`).
    Mesh,
    /// The meshes of a planetary set (sun–planet and ring–planet share one frequency).
    Planetary,
}

/// A mesh or planetary set with tooth counts, at given parameter values.
#[derive(Clone, Debug, PartialEq)]
pub struct ToothedMesh {
    /// The mesh's or set's name.
    pub name: &'static str,
    /// Mesh or planetary set.
    pub kind: ToothedKind,
    /// The first gear (a mesh's driving gear, a set's sun): its body, `None` for ground.
    pub gear: Option<&'static str>,
    /// Its tooth count.
    pub teeth: f64,
    /// The second gear (a mesh's driven gear, a set's ring).
    pub other: Option<&'static str>,
    /// Its tooth count.
    pub other_teeth: f64,
    /// The body carrying the axes (a housing, the carrier); `None` for the frame.
    pub housing: Option<&'static str>,
    /// In this variant, the state of the mesh phase φ when the mesh is excited (its
    /// stiffness or transmission error a law of φ); `None` otherwise.
    pub phase_state: Option<usize>,
    /// The parameter that is the imposed mean speed of an excited mesh declared with
    /// `phase: speed(PARAM)` (φ̇ = z·PARAM); `None` when the phase follows the gear's angle
    /// (or the speed is an expression).
    pub imposed_speed: Option<&'static str>,
}

impl ToothedMesh {
    /// The mesh frequency (rad/s) from the body speeds, `speed(body)` in rad/s (ground 0):
    /// `z·|Ω_gear − Ω_housing|` of the first gear, or of the second where the first is the
    /// frame (equal by the ratio of the teeth).
    pub fn frequency(&self, speed: impl Fn(&str) -> f64) -> f64 {
        let rel = |g: Option<&str>| g.map_or(0.0, &speed) - self.housing.map_or(0.0, &speed);
        if self.gear.is_some() || self.other.is_none() {
            self.teeth * rel(self.gear).abs()
        } else {
            self.other_teeth * rel(self.other).abs()
        }
    }
}

/// Every toothed contact's mesh frequency (rad/s) at state `x`, in declaration order, with
/// the body speeds from [`Model::quantities`].
pub fn mesh_frequencies<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    x: &[f64; N],
) -> Vec<(&'static str, f64)> {
    let q = model.quantities(p);
    let speed = |body: &str| -> f64 {
        q.iter()
            .find(|(n, _)| n.strip_prefix("speed(").and_then(|r| r.strip_suffix(')')) == Some(body))
            .map_or(0.0, |(_, row)| row.iter().map(|&(s, c)| c * x[s]).sum())
    };
    model
        .meshes(p)
        .iter()
        .map(|m| (m.name, m.frequency(speed)))
        .collect()
}

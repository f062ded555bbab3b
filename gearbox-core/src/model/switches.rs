//! The switching elements of a variant (clutches, brakes, freewheels, lossy meshes, backlash
//! contacts): what they are, their phases, the mode of all of them together, and the values
//! the mode logic reads.

#[cfg(doc)]
use super::variant::Model;

/// The most switching elements (clutches, brakes, freewheels, lossy meshes, backlash
/// contacts) a train may have: a [`SwitchMode`] is a fixed array of this size.
pub const MAX_SWITCHES: usize = 32;

/// What kind of switching element a [`SwitchInfo`] describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SwitchKind {
    /// A friction clutch between two bodies, or a brake (a clutch to ground): kinetic and
    /// static torque capacities; stuck, sliding either way, or free (no capacity).
    Clutch,
    /// A one-way clutch: locked while the driving side would overrun the driven one, else
    /// free to overrun (with an optional drag and holding capacity in that direction).
    Freewheel,
    /// A rigid mesh with efficiencies by the direction of power flow, which can self-lock.
    Lossy,
    /// A contact with play (a compliant mesh or a shaft with backlash).
    Backlash,
}

/// A switching element of a variant, for the mode logic and listings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SwitchInfo {
    /// The element's name as declared.
    pub name: &'static str,
    /// Its kind.
    pub kind: SwitchKind,
    /// A backlash whose damping is limited by its spring torque (`contact: limited`);
    /// `false` for every other element.
    pub limited: bool,
}

/// The phase of one switching element.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Phase {
    /// Sliding (clutch), rolling (lossy mesh) or in contact (backlash) in the positive sense:
    /// slip > 0, or deflection beyond +b/2.
    #[default]
    Forward,
    /// The same in the negative sense.
    Backward,
    /// Held: the slip is zero and the element is a rigid constraint whose torque is its
    /// multiplier (a locked clutch or freewheel, a self-locked lossy mesh).
    Stuck,
    /// Transmits nothing: a clutch without capacity, a backlash inside its gap.
    Free,
}

/// The discrete state of a variant: one [`Phase`] per switching element (in the order of
/// [`Model::SWITCHES`]) and a branch of its law within the phase: for a lossy mesh which
/// side drives (0: gear `a`, power flowing a → b; 1: gear `b`), for a backlash in contact
/// which piece of its contact law acts (0: spring plus damper; 1: clipped at zero, or, with
/// `contact: limited`, twice the spring torque; 2: clipped), so that the equations are smooth
/// within a mode and every kink is an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SwitchMode {
    len: u8,
    phase: [Phase; MAX_SWITCHES],
    branch: [u8; MAX_SWITCHES],
}

impl Default for SwitchMode {
    fn default() -> Self {
        SwitchMode::new(0)
    }
}

impl SwitchMode {
    /// `n` elements, all [`Phase::Forward`], gear `a` driving.
    pub fn new(n: usize) -> Self {
        SwitchMode {
            len: n.min(MAX_SWITCHES) as u8,
            phase: [Phase::Forward; MAX_SWITCHES],
            branch: [0; MAX_SWITCHES],
        }
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.len as usize
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The phase of element `i` ([`Phase::Forward`] beyond the last).
    #[inline]
    pub fn phase(&self, i: usize) -> Phase {
        self.phase.get(i).copied().unwrap_or_default()
    }

    /// Set the phase of element `i`.
    pub fn set_phase(&mut self, i: usize, p: Phase) {
        if i < self.len() {
            self.phase[i] = p;
        }
    }

    /// Lossy mesh `i`: whether gear `a` drives (branch 0).
    #[inline]
    pub fn a_drives(&self, i: usize) -> bool {
        self.branch(i) == 0
    }

    /// Set which side of lossy mesh `i` drives.
    pub fn set_a_drives(&mut self, i: usize, a: bool) {
        self.set_branch(i, if a { 0 } else { 1 });
    }

    /// The branch of element `i`'s law (see the type's documentation).
    #[inline]
    pub fn branch(&self, i: usize) -> u8 {
        self.branch.get(i).copied().unwrap_or(0)
    }

    /// Set the branch of element `i`.
    pub fn set_branch(&mut self, i: usize, b: u8) {
        if i < self.len() {
            self.branch[i] = b;
        }
    }

    /// The phases, in element order.
    pub fn phases(&self) -> &[Phase] {
        &self.phase[..self.len()]
    }
}

/// What the mode logic needs of one switching element at a state, in a mode (see
/// [`Model::switch_values`]). Units are those of the element: N·m and rad/s for clutches,
/// brakes, freewheels and lossy meshes (referred to gear `a`), N or N·m and m or rad for a
/// backlash contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SwitchValues {
    /// Clutch, brake, freewheel: the slip speed `w·Ω` (first body minus second); lossy
    /// mesh: the speed of gear `a` relative to its housing; backlash: the deflection.
    pub slip: f64,
    /// Its time derivative in this mode.
    pub slip_rate: f64,
    /// The torque the element transmits along its direction: the constraint torque when
    /// [`Phase::Stuck`], the friction torque when sliding; lossy mesh: the loss torque
    /// referred to gear `a` (the one stuck would need, when stuck); backlash: the contact
    /// force.
    pub force: f64,
    /// Kinetic (sliding) capacity at this slip speed, ≥ 0; backlash: the spring's part of
    /// the contact force.
    pub kinetic: f64,
    /// When stuck, the element holds while `lower ≤ force ≤ upper` (a clutch `±` its static
    /// capacity; a freewheel `[−overrun capacity, +∞)`; a lossy mesh the band its efficiencies
    /// allow for the torque gear `a` receives).
    pub lower: f64,
    /// See [`lower`](Self::lower).
    pub upper: f64,
    /// Clutch: engaged (static capacity > 0); otherwise free.
    pub engaged: bool,
    /// Lossy mesh: the torque gear `a` receives, whose sign along the motion decides which
    /// side drives; backlash: the damper's part of the contact force.
    pub drive: f64,
    /// Backlash: half the play.
    pub half_gap: f64,
}

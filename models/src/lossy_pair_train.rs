//! A gear pair whose mesh loses power by the direction of its flow.

gearbox_core::gear_train! {
    /// A pinion and a gear, each driven by its own torque and turning against viscous
    /// drag, joined by a rigid mesh with efficiencies: η_f when the pinion drives, η_b when
    /// the gear drives back. The loss follows the power flow, switching exactly where it
    /// reverses, and the mesh self-locks when neither side can drive the other.
    pub train lossy_pair {
        /// Pinion inertia [kg·m²]
        param j_a = 0.02;
        /// Gear inertia [kg·m²]
        param j_b = 0.4;
        /// Pinion pitch radius [m]
        param r_a = 0.05;
        /// Gear pitch radius [m]
        param r_b = 0.2;
        /// Mesh efficiency when the pinion drives [-]
        param eta_f = 0.96;
        /// Mesh efficiency when the gear drives [-]
        param eta_b = 0.92;
        /// Pinion drag [N·m·s/rad]
        param c_a = 0.04;
        /// Gear drag [N·m·s/rad]
        param c_b = 1.5;

        /// Torque on the pinion [N·m]
        input t_a;
        /// Torque on the gear [N·m]
        input t_b;

        body gear_a { inertia: j_a }
        body gear_b { inertia: j_b }
        mesh mesh: gear_a(r_a) -> gear_b(r_b) { lossy { forward: eta_f, backward: eta_b } }
        damper drag_a: gear_a -> ground { damping: c_a }
        damper drag_b: gear_b -> ground { damping: c_b }
        torque t_a -> gear_a;
        torque t_b -> gear_b;

        /// Pinion speed [rad/s]
        output speed_a = speed(gear_a);
        /// Gear speed [rad/s]
        output speed_b = speed(gear_b);
    }
}

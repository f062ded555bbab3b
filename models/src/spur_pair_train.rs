//! A spur gear pair with a time-varying mesh stiffness and a transmission error: the
//! parametrically excited mesh of Kahraman & Singh's studies.

gearbox_core::gear_train! {
    /// A spur pinion driving a gear (module 4 mm, 20 and 40 teeth, ratio 2): the mesh a
    /// spring and damper along the line of action whose stiffness varies as pairs of teeth
    /// enter and leave contact, k_m·(1 + eps·cos φ), with a static transmission error
    /// e_te·sin φ added to the deflection; φ is the mesh phase at the pinion's imposed mean
    /// speed `omega` (φ̇ = z_p·omega), the torsional motion being the vibration about that
    /// rotation. The pinion is driven by a torque, the gear loaded by a viscous brake.
    pub train spur_pair {
        /// Pinion inertia [kg·m²]
        param j_p = 1.0e-3;
        /// Gear inertia [kg·m²]
        param j_g = 4.0e-3;
        /// Pinion pitch radius (m·z_p/2) [m]
        param r_p = 0.04;
        /// Gear pitch radius (m·z_g/2) [m]
        param r_g = 0.08;
        /// Pinion tooth count [1]
        param z_p = 20.0;
        /// Gear tooth count [1]
        param z_g = 40.0;
        /// Mean mesh stiffness along the line of action [N/m]
        param k_m = 2.0e8;
        /// Mesh damping along the line of action (ζ ≈ 0.03 of the mesh mode) [N·s/m]
        param c_m = 500.0;
        /// Relative amplitude of the mesh-stiffness variation [1]
        param eps = 0.2;
        /// Amplitude of the static transmission error [m]
        param e_te = 5.0e-7;
        /// Imposed mean speed of the pinion (the mesh phase runs at z_p·omega) [rad/s]
        param omega = 157.07963267948966;
        /// Viscous brake on the gear (the load) [N·m·s/rad]
        param b_g = 0.1;

        /// Pinion torque [N·m]
        input t_p;

        body pinion { inertia: j_p }
        body gear { inertia: j_g }
        mesh mesh: pinion(r_p) -> gear(r_g) {
            teeth: z_p -> z_g,
            compliant {
                stiffness: k_m, damping: c_m,
                variation: |phi| 1.0 + eps * phi.cos(),
                error: |phi| e_te * phi.sin(),
                phase: speed(omega),
            },
        }
        damper brake: gear -> ground { damping: b_g }
        torque t_p -> pinion;

        /// Dynamic transmission error r_p·θ_p − r_g·θ_g along the line of action [m]
        output dte = deflection(mesh);
        /// Contact force along the line of action (negative: the teeth would separate) [N]
        output mesh_force = torque(mesh);
        /// Pinion speed [rad/s]
        output pinion_speed = speed(pinion);
        /// Gear speed [rad/s]
        output gear_speed = speed(gear);
    }
}

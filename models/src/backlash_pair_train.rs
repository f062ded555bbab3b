//! A gear pair with backlash: gear rattle and impacts.

gearbox_core::gear_train! {
    /// A pinion driving a gear through a compliant mesh with backlash: inside the play the
    /// teeth are apart and no force acts; in contact the mesh spring and damper act along
    /// the line of action, the contact force never pulling (clipped at zero). The gear turns
    /// against viscous drag.
    pub train backlash_pair {
        /// Pinion inertia [kg·m²]
        param j1 = 0.02;
        /// Gear inertia [kg·m²]
        param j2 = 0.05;
        /// Pinion pitch radius [m]
        param r1 = 0.04;
        /// Gear pitch radius [m]
        param r2 = 0.1;
        /// Mesh stiffness along the line of action [N/m]
        param k = 2.0e7;
        /// Mesh damping along the line of action [N·s/m]
        param c = 300.0;
        /// Total backlash along the line of action (free range ±b/2) [m]
        param b = 3.0e-4;
        /// Viscous drag on the gear [N·m·s/rad]
        param b2 = 0.1;

        /// Pinion torque [N·m]
        input t1;

        body gear1 { inertia: j1 }
        body gear2 { inertia: j2 }
        mesh mesh: gear1(r1) -> gear2(r2) {
            compliant { stiffness: k, damping: c, backlash: b },
        }
        damper drag: gear2 -> ground { damping: b2 }
        torque t1 -> gear1;

        /// Mesh deflection along the line of action, r1·θ1 − r2·θ2 [m]
        output mesh_deflection = deflection(mesh);
        /// Pinion speed [rad/s]
        output speed1 = speed(gear1);
        /// Gear speed [rad/s]
        output speed2 = speed(gear2);
    }
}

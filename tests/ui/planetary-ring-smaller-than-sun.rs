gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param r_s = 0.1;
        param r_r = 0.05;
        input tq;
        body sun { inertia: j }
        body carrier { inertia: j }
        planetary stage {
            sun: sun(r_s), ring: ground(r_r), carrier: carrier, //~ ERROR
            planets: 3, planet_inertia: j, planet_mass: j,
        }
        torque tq -> sun;
    }
}
fn main() {}

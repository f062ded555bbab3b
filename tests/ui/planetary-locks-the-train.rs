gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param r = 0.1;
        input tq;
        body sun { inertia: j }
        planetary stage { //~ ERROR
            sun: sun(r), ring: ground(0.3), carrier: ground,
            planets: 3, planet_inertia: j, planet_mass: j,
        }
        torque tq -> sun;
    }
}
fn main() {}

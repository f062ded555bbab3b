gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param r = 0.1;
        input tq;
        body sun { inertia: j }
        body ring { inertia: j }
        body carrier { inertia: j }
        planetary stage {
            sun: sun(r), ring: ring(0.3), carrier: carrier,
            planets: 3, planet_inertia: j, planet_mass: j,
        }
        torque tq -> sun;
        variant rigid { states [speed(sun), speed(ring), speed(carrier)] } //~ ERROR
    }
}
fn main() {}

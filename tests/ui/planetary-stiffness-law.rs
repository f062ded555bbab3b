// A stiffness law `|d| …` where the element takes a value (a planetary set's contact
// stiffness): a DSL error that says which properties take a law.
gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param r_s = 0.025;
        param r_r = 0.1;
        param k = 3.0e8;
        input tq;
        body sun { inertia: j }
        body carrier { inertia: j }
        planetary set {
            sun: sun(r_s), ring: ground(r_r), carrier: carrier,
            planets: 3, planet_inertia: j, planet_mass: j,
            compliant { sun_stiffness: |d| k * d, ring_stiffness: k }, //~ ERROR
        }
        torque tq -> sun;
    }
}
fn main() {}

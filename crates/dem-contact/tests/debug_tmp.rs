use dem_contact::*;
use dem_core::{Quat, Vec3};
#[test]
fn dbg() {
    let law = ContactModel {
        normal: Hertz { effective_modulus: 5.4945e7 },
        damping: ViscousDamping { damping_ratio: 0.0 },
        tangential: ThorntonYin { effective_shear_modulus: 1.131e7, friction: 0.7469632715313634 },
    };
    let mut q0 = Quat::identity().into_inner();
    q0.coords.x = 0.25001724321116103;
    q0.coords.y = 0.0;
    q0.coords.z = 0.0;
    q0.coords.w = 0.9682413842101003;
    let q = Quat::new_normalize(q0);
    let shift = Vec3::new(0.7673672762105653, -0.9476996177470693, 0.0);
    let r = [0.00025405467828689175, 0.0009555284618742292];
    let mut x = [Vec3::new(0.00038621021376850654, 0.0008980389036753713, -0.0007122754058003104), Vec3::zeros()];
    let v = [
        Vec3::new(0.9594941943447938, 0.3979879069500995, -0.7369050699113019),
        Vec3::new(-0.4082812578718818, 0.8356563738993558, -0.9277693846884183),
    ];
    let w = [Vec3::new(0.0, 0.0, 1439.839789168797), Vec3::new(0.0, 822.2710178888732, 1274.4743958573658)];
    let mut y = [q * x[0] + shift, q * x[1] + shift];
    let u = [q * v[0], q * v[1]];
    let wm = [q * w[0], q * w[1]];
    let (mut h1, mut h2) = (ThorntonYinHistory::default(), ThorntonYinHistory::default());
    for step in 0..8 {
        let g =
            ContactGeometry::new(x[0] - x[1], r[0], r[1], 4.981964672152021e-6, v[0], w[0], v[1], w[1], 1e-7).unwrap();
        let h = ContactGeometry::new(y[0] - y[1], r[0], r[1], 4.981964672152021e-6, u[0], wm[0], u[1], wm[1], 1e-7)
            .unwrap();
        let f = law.evaluate(&g, &mut h1);
        let fm = law.evaluate(&h, &mut h2);
        let cap = 0.7469632715313634 * law.normal.evaluate(g.overlap, g.effective_radius).force;
        println!(
            "{step}: P {:e} {:e} regime {:?} {:?} |T|/cap {:.12} {:.12} T* {:e} {:e} incr.axis {:e}",
            f.dissipation_power,
            fm.dissipation_power,
            h1.regime,
            h2.regime,
            h1.load.norm() / cap,
            h2.load.norm() / cap,
            h1.unloading_from,
            h2.unloading_from,
            g.tangential_velocity().dot(&h1.axis)
        );
        for k in 0..2 {
            x[k] += v[k] * 1e-7;
            y[k] += u[k] * 1e-7;
        }
    }
}

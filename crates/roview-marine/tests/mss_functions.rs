//! The MSS-named functions against hand-derived cases and the identities
//! Fossen proves for them. Pins the sign conventions: a flipped sign in
//! `m2c` or `gvect` turns drag or restoring into positive feedback.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use roview_marine::{gvect, hmtrx, m2c, rigid_body_mass_matrix, rzyx, smtrx, tzyx};

const EPS: f64 = 1e-12;

fn sample_vectors() -> Vec<Vector6<f64>> {
    vec![
        Vector6::new(1.0, -0.5, 0.25, 0.1, -0.2, 0.3),
        Vector6::new(-1.5, 1.1, -1.4, -0.3, 0.05, -0.52),
        Vector6::new(0.3, 0.0, 0.9, 0.0, 0.4, 0.0),
    ]
}

fn sample_mass_matrix() -> Matrix6<f64> {
    let inertia = Matrix3::new(0.26, -0.01, 0.02, -0.01, 0.23, 0.005, 0.02, 0.005, 0.37);
    let m_rb = rigid_body_mass_matrix(13.5, &inertia, &Vector3::new(0.01, -0.02, 0.03));
    m_rb + Matrix6::from_diagonal(&Vector6::new(6.36, 7.12, 18.69, 0.186, 0.135, 0.222))
}

#[test]
fn smtrx_is_the_cross_product() {
    let a = Vector3::new(1.0, -2.0, 3.0);
    let b = Vector3::new(-0.5, 4.0, 2.5);
    assert!((smtrx(&a) * b - a.cross(&b)).norm() < EPS);
    assert!((smtrx(&a) + smtrx(&a).transpose()).norm() < EPS);
    assert_eq!(smtrx(&a)[(0, 1)], -3.0);
    assert_eq!(smtrx(&a)[(1, 0)], 3.0);
}

#[test]
fn hmtrx_moves_velocity_to_a_point() {
    // The velocity of the point r of a rigid body is v + ω × r.
    let r = Vector3::new(0.2, -0.1, 0.05);
    let nu = Vector6::new(1.0, 0.5, -0.2, 0.3, -0.4, 0.6);
    let moved = hmtrx(&r) * nu;
    let v = Vector3::new(nu[0], nu[1], nu[2]);
    let w = Vector3::new(nu[3], nu[4], nu[5]);
    let expected = v + w.cross(&r);
    for i in 0..3 {
        assert!((moved[i] - expected[i]).abs() < EPS);
        assert!((moved[i + 3] - nu[i + 3]).abs() < EPS);
    }
}

#[test]
fn rzyx_is_a_rotation_composed_z_y_x() {
    let (phi, theta, psi) = (0.3, -0.2, 2.1);
    let r = rzyx(phi, theta, psi);
    assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
    assert!((r.determinant() - 1.0).abs() < 1e-12);
    let rx = rzyx(phi, 0.0, 0.0);
    let ry = rzyx(0.0, theta, 0.0);
    let rz = rzyx(0.0, 0.0, psi);
    assert!((rz * ry * rx - r).norm() < 1e-12);
    // Yaw 90°: body x (forward) points east, NED y.
    let fwd = rzyx(0.0, 0.0, std::f64::consts::FRAC_PI_2) * Vector3::x();
    assert!((fwd - Vector3::y()).norm() < 1e-12);
    // Pitch up (θ > 0): the nose rises, i.e. forward gets a negative down component.
    let fwd = rzyx(0.0, 0.2, 0.0) * Vector3::x();
    assert!(fwd.z < 0.0);
}

#[test]
fn tzyx_maps_body_rates_to_euler_rates() {
    let (phi, theta, psi) = (0.25, -0.35, 1.0);
    let w = Vector3::new(0.3, -0.2, 0.5);
    let t = tzyx(phi, theta).expect("regular attitude");
    let rate = t * w;
    // Finite difference: R(Θ + h Θ̇) ≈ R(Θ) (I + h S(ω)).
    let h = 1e-6;
    let r0 = rzyx(phi, theta, psi);
    let r1 = rzyx(phi + h * rate.x, theta + h * rate.y, psi + h * rate.z);
    let predicted = r0 * (Matrix3::identity() + smtrx(&w) * h);
    assert!(
        (r1 - predicted).norm() < 1e-10,
        "{}",
        (r1 - predicted).norm()
    );
    assert!((tzyx(0.0, 0.0).unwrap() - Matrix3::identity()).norm() < EPS);
    assert!(tzyx(0.1, std::f64::consts::FRAC_PI_2).is_none());
}

#[test]
fn m2c_is_skew_symmetric_and_does_no_work() {
    let m = sample_mass_matrix();
    for nu in sample_vectors() {
        let c = m2c(&m, &nu);
        assert!((c + c.transpose()).norm() < 1e-12, "C not skew-symmetric");
        assert!(nu.dot(&(c * nu)).abs() < 1e-12, "νᵀCν ≠ 0");
    }
}

#[test]
fn m2c_hand_derived_centripetal_and_munk_terms() {
    let m = Matrix6::from_diagonal(&Vector6::new(17.5, 24.7, 26.6, 0.28, 0.28, 0.28));
    // Surge with yaw: C ν = [0, m11 u r, 0, 0, 0, 0]ᵀ... with sign of -S(M11 ν1) ν2.
    let (u, r) = (1.2, 0.4);
    let f =
        m2c(&m, &Vector6::new(u, 0.0, 0.0, 0.0, 0.0, r)) * Vector6::new(u, 0.0, 0.0, 0.0, 0.0, r);
    assert!((f[1] - 17.5 * u * r).abs() < 1e-12);
    assert!(f[0].abs() < 1e-12 && f[5].abs() < 1e-12);
    // Surge with sway: the Munk moment N = (m22 − m11) u v.
    let v = -0.5;
    let f =
        m2c(&m, &Vector6::new(u, v, 0.0, 0.0, 0.0, 0.0)) * Vector6::new(u, v, 0.0, 0.0, 0.0, 0.0);
    assert!((f[5] - (24.7 - 17.5) * u * v).abs() < 1e-12);
    // m2c uses only the symmetric part of M.
    let mut skewed = m;
    skewed[(0, 5)] += 3.0;
    skewed[(5, 0)] -= 3.0;
    let nu = sample_vectors()[0];
    assert!((m2c(&skewed, &nu) - m2c(&m, &nu)).norm() < 1e-12);
}

#[test]
fn gvect_hand_cases() {
    let zero = Vector3::zeros();
    let below = Vector3::new(0.0, 0.0, 0.02);
    // Neutral, CG under CB, upright: no restoring force at all.
    assert!(gvect(100.0, 100.0, 0.0, 0.0, &below, &zero).norm() < EPS);
    // 2% heavy, upright: only heave, −(W − B), so M ν̇ = −g pushes down (+z).
    let g = gvect(117.72, 115.37, 0.0, 0.0, &below, &zero);
    assert!((g[2] + (117.72 - 115.37)).abs() < 1e-12);
    assert!(g[0].abs() < EPS && g[1].abs() < EPS && g[3].abs() < EPS);
    // Rolled and pitched with CG below CB: the moments oppose the angle.
    let phi = 0.2;
    let g = gvect(100.0, 100.0, 0.0, phi, &below, &zero);
    assert!((g[3] - 0.02 * 100.0 * phi.sin()).abs() < 1e-12);
    assert!(
        g[3] > 0.0,
        "roll moment must restore: ṗ ∝ −g_K < 0 for φ > 0"
    );
    let theta = -0.15;
    let g = gvect(100.0, 100.0, theta, 0.0, &below, &zero);
    assert!((g[4] - 0.02 * 100.0 * theta.sin()).abs() < 1e-12);
    assert!(g[4] < 0.0);
}

#[test]
fn rigid_body_mass_matrix_structure() {
    let (m, zg) = (12.0, 0.02);
    let inertia = Matrix3::from_diagonal(&Vector3::new(0.16, 0.17, 0.18));
    let mrb = rigid_body_mass_matrix(m, &inertia, &Vector3::new(0.0, 0.0, zg));
    assert!((mrb - mrb.transpose()).norm() < EPS);
    assert!(mrb.cholesky().is_some(), "M_RB must be positive definite");
    // Fossen 2021 eq. 3.44 with r_g = [0, 0, z_g].
    assert!((mrb[(0, 4)] - m * zg).abs() < EPS);
    assert!((mrb[(1, 3)] + m * zg).abs() < EPS);
    assert!((mrb[(3, 3)] - (0.16 + m * zg * zg)).abs() < EPS);
    assert!((mrb[(4, 4)] - (0.17 + m * zg * zg)).abs() < EPS);
    assert!((mrb[(5, 5)] - 0.18).abs() < EPS);
    assert!((mrb[(2, 2)] - m).abs() < EPS);
}

//! Functions of Fossen's Marine Systems Simulator (MSS) toolbox, same names,
//! definitions and sign conventions, on nalgebra types.
//!
//! Source: T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion
//! Control*, 2nd ed., Wiley 2021, and the MSS toolbox files `Smtrx.m`,
//! `Hmtrx.m`, `Rzyx.m`, `Tzyx.m`, `m2c.m` and `gvect.m`. All vectors are in
//! Fossen's frames: NED for the earth-fixed frame, body x forward, y
//! starboard, z down.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// `Smtrx(a)`: the skew-symmetric matrix `S(a)` such that `S(a) b = a × b`.
pub fn smtrx(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(
        0.0, -a.z, a.y, //
        a.z, 0.0, -a.x, //
        -a.y, a.x, 0.0,
    )
}

/// `Hmtrx(r)`: the 6×6 system transformation matrix
/// `H(r) = [I₃ S(r)ᵀ; 0₃ I₃]` that moves a generalised velocity from the
/// body origin to the point `r` (Fossen 2021, eq. 3.29).
pub fn hmtrx(r: &Vector3<f64>) -> Matrix6<f64> {
    let mut h = Matrix6::identity();
    h.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&smtrx(r).transpose());
    h
}

/// `Rzyx(phi, theta, psi)`: the rotation matrix `R ∈ SO(3)` from body to NED
/// for the zyx Euler angles (roll φ, pitch θ, yaw ψ), in radians.
pub fn rzyx(phi_rad: f64, theta_rad: f64, psi_rad: f64) -> Matrix3<f64> {
    let (sphi, cphi) = phi_rad.sin_cos();
    let (sth, cth) = theta_rad.sin_cos();
    let (spsi, cpsi) = psi_rad.sin_cos();
    Matrix3::new(
        cpsi * cth,
        -spsi * cphi + cpsi * sth * sphi,
        spsi * sphi + cpsi * cphi * sth,
        spsi * cth,
        cpsi * cphi + sphi * sth * spsi,
        -cpsi * sphi + sth * spsi * cphi,
        -sth,
        cth * sphi,
        cth * cphi,
    )
}

/// `Tzyx(phi, theta)`: the Euler-rate transformation `Θ̇ = T(Θ) ω`.
///
/// Returns `None` at the singularity `cos θ = 0` (θ = ±90°), where the MSS
/// function raises an error.
pub fn tzyx(phi_rad: f64, theta_rad: f64) -> Option<Matrix3<f64>> {
    let (sphi, cphi) = phi_rad.sin_cos();
    let (sth, cth) = theta_rad.sin_cos();
    if cth.abs() < 1e-9 {
        return None;
    }
    Some(Matrix3::new(
        1.0,
        sphi * sth / cth,
        cphi * sth / cth,
        0.0,
        cphi,
        -sphi,
        0.0,
        sphi / cth,
        cphi / cth,
    ))
}

/// `m2c(M, nu)`: the Coriolis–centripetal matrix `C(ν)` of a 6×6 mass
/// matrix, from its symmetric part (Fossen 2021, Theorem 3.2):
///
/// ```text
/// C(ν) = [ 0₃           −S(M₁₁ν₁ + M₁₂ν₂) ]
///        [ −S(M₁₁ν₁ + M₁₂ν₂)  −S(M₂₁ν₁ + M₂₂ν₂) ]
/// ```
///
/// `C` is skew-symmetric, so `νᵀ C(ν) ν = 0`: it does no work.
pub fn m2c(m: &Matrix6<f64>, nu: &Vector6<f64>) -> Matrix6<f64> {
    let m = (m + m.transpose()) * 0.5;
    let m11 = m.fixed_view::<3, 3>(0, 0);
    let m12 = m.fixed_view::<3, 3>(0, 3);
    let m21 = m.fixed_view::<3, 3>(3, 0);
    let m22 = m.fixed_view::<3, 3>(3, 3);
    let nu1 = nu.fixed_rows::<3>(0);
    let nu2 = nu.fixed_rows::<3>(3);
    let dt_dnu1 = m11 * nu1 + m12 * nu2;
    let dt_dnu2 = m21 * nu1 + m22 * nu2;
    let s1 = smtrx(&dt_dnu1);
    let s2 = smtrx(&dt_dnu2);
    let mut c = Matrix6::zeros();
    c.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s1));
    c.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-s1));
    c.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-s2));
    c
}

/// `gvect(W, B, theta, phi, r_bg, r_bb)`: the restoring forces and moments
/// `g(η)` of a submerged body with weight `W` and buoyancy `B` (N), centre
/// of gravity `r_bg` and centre of buoyancy `r_bb` (m, body frame from the
/// body origin). Note the MSS argument order: θ before φ.
pub fn gvect(
    w_n: f64,
    b_n: f64,
    theta_rad: f64,
    phi_rad: f64,
    r_bg_m: &Vector3<f64>,
    r_bb_m: &Vector3<f64>,
) -> Vector6<f64> {
    let (sth, cth) = theta_rad.sin_cos();
    let (sphi, cphi) = phi_rad.sin_cos();
    let (xg, yg, zg) = (r_bg_m.x, r_bg_m.y, r_bg_m.z);
    let (xb, yb, zb) = (r_bb_m.x, r_bb_m.y, r_bb_m.z);
    Vector6::new(
        (w_n - b_n) * sth,
        -(w_n - b_n) * cth * sphi,
        -(w_n - b_n) * cth * cphi,
        -(yg * w_n - yb * b_n) * cth * cphi + (zg * w_n - zb * b_n) * cth * sphi,
        (zg * w_n - zb * b_n) * sth + (xg * w_n - xb * b_n) * cth * cphi,
        -(xg * w_n - xb * b_n) * cth * sphi - (yg * w_n - yb * b_n) * sth,
    )
}

/// The rigid-body mass matrix `M_RB` about the body origin, from the mass,
/// the inertia dyadic about the centre of gravity and the CG offset
/// (Fossen 2021, eq. 3.44: `M_RB = Hᵀ(r_bg) diag(m I₃, I_g) H(r_bg)`; the
/// MSS toolbox builds it the same way).
pub fn rigid_body_mass_matrix(
    mass_kg: f64,
    inertia_cg_kgm2: &Matrix3<f64>,
    r_bg_m: &Vector3<f64>,
) -> Matrix6<f64> {
    let mut m_cg = Matrix6::zeros();
    m_cg.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * mass_kg));
    m_cg.fixed_view_mut::<3, 3>(3, 3).copy_from(inertia_cg_kgm2);
    let h = hmtrx(r_bg_m);
    h.transpose() * m_cg * h
}

//! Measures the macrofouling share of the underwater hull in the
//! fouling-mask view against the growth threshold (calibration aid).
use glam::Vec3;
use roview_render::*;
fn main() {
    let text = std::fs::read_to_string("assets/vessels/supply-vessel.toml").unwrap();
    let v = roview_vessel::Vessel::from_toml(&text, "v").unwrap();
    let h = roview_vessel::Harbour::new(v);
    let r = Renderer::new_headless().unwrap();
    let mut scene = RenderScene::open_water(35.0);
    scene.meshes = harbour_meshes(&h);
    scene.camera = Camera {
        position: Vec3::new(0.0, -3.0, 30.0),
        forward: Vec3::new(0.0, 0.0, -1.0),
        up: Vec3::Y,
        fov_y_deg: 80.0,
    };
    scene.view = View::FoulingMask;
    for lof in 2..=5u8 {
        scene.fouling_lof = lof;
        let f = r.render(&scene, 256, 144).unwrap();
        let hull = f.radiance.iter().filter(|p| p[2] > 0.5).count();
        let mac = f
            .radiance
            .iter()
            .filter(|p| p[2] > 0.5 && p[0] > 0.5)
            .count();
        println!(
            "lof {lof} threshold {} macro {:.3} of {hull}",
            macrofouling_threshold(lof),
            mac as f32 / hull as f32
        );
    }
}

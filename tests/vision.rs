//! The Robot Localisation Module (thesis 3.3) against synthetic frames rendered through a known
//! camera: the thesis's three 10 cm markers (1.6 cm white border) on robots under a camera 1.9 m
//! above the shop floor, at 1280 x 720, with lens distortion, blur, noise and lighting
//! gradients. Needs the `vision` feature (OpenCV); `.ci/run` installs OpenCV and runs these.
#![cfg(feature = "vision")]

use agv_supervisor::geometry::{wrap_angle_rad, Point, Pose};
use agv_supervisor::net::central_node::CentralNode;
use agv_supervisor::net::config::load_fleet_config;
use agv_supervisor::proto::wire::{self, Inbound};
use agv_supervisor::vision::calibration;
use agv_supervisor::vision::detector::{MarkerDetector, Tuning};
use agv_supervisor::vision::localiser::Localiser;
use agv_supervisor::vision::marker::{
    MarkerGeometry, THESIS_MARKER_BORDER_M, THESIS_MARKER_IDS, THESIS_MARKER_SIDE_M,
};
use agv_supervisor::vision::synthetic::{
    chessboard_plane, floor_plane, robot_planes, thesis_overhead_camera, Lighting, RobotLook,
    SyntheticCamera,
};
use agv_supervisor::vision::{CameraModel, Dictionary, FloorRegistration};
use opencv::core::{Mat, Vector};
use opencv::imgcodecs;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Height of the marker's face above the floor on the test robots.
const MARKER_HEIGHT_M: f64 = 0.09;
const SHOP_FLOOR_M: (f64, f64) = (1.73, 1.23);

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("agv-vision-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Removes a test's files, unless `AGV_VISION_KEEP` is set (to look at the rendered frames and
/// the debug view).
fn clean_up(dir: &Path) {
    if std::env::var_os("AGV_VISION_KEEP").is_some() {
        println!("kept {}", dir.display());
    } else {
        let _ = std::fs::remove_dir_all(dir);
    }
}

fn robot(marker: u32, pose: Pose) -> RobotLook {
    RobotLook {
        marker,
        pose,
        side_m: THESIS_MARKER_SIDE_M,
        border_m: THESIS_MARKER_BORDER_M,
        height_m: MARKER_HEIGHT_M,
    }
}

fn render(
    synthetic: &SyntheticCamera,
    floor: &FloorRegistration,
    robots: &[RobotLook],
    lighting: &Lighting,
    seed: u64,
) -> Mat {
    let mut planes = vec![floor_plane(floor, SHOP_FLOOR_M.0, SHOP_FLOOR_M.1).unwrap()];
    for r in robots {
        planes.extend(robot_planes(floor, Dictionary::DEFAULT, r).unwrap());
    }
    synthetic.render(&planes, 90, lighting, seed).unwrap()
}

/// Three robots at random places and headings on the floor, at least 25 cm apart.
fn random_robots(rng: &mut ChaCha8Rng) -> Vec<RobotLook> {
    let mut placed: Vec<RobotLook> = Vec::new();
    while placed.len() < 3 {
        let p = Pose::new(
            rng.random_range(0.12..SHOP_FLOOR_M.0 - 0.12),
            rng.random_range(0.12..SHOP_FLOOR_M.1 - 0.12),
            rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
        );
        if placed
            .iter()
            .all(|o| o.pose.position().distance_m(p.position()) > 0.25)
        {
            placed.push(robot(THESIS_MARKER_IDS[placed.len()], p));
        }
    }
    placed
}

fn localiser(camera: CameraModel, floor: FloorRegistration, tuning: Tuning) -> Localiser {
    Localiser {
        camera,
        floor,
        geometry: MarkerGeometry {
            plane_height_m: MARKER_HEIGHT_M,
            ..MarkerGeometry::default()
        },
        robots: THESIS_MARKER_IDS.to_vec(),
        detector: MarkerDetector::new(Dictionary::DEFAULT, tuning).unwrap(),
    }
}

fn angle_error_deg(a: f64, b: f64) -> f64 {
    wrap_angle_rad(a - b).abs().to_degrees()
}

/// Over a run of random frames: robots' markers found of those shown, detections of ids that
/// are no robot's (misreads), and the worst position (m) and angle (deg) error.
struct Measured {
    found: usize,
    total: usize,
    foreign: usize,
    worst_m: f64,
    worst_deg: f64,
    /// The same detections placed by solvePnP on the marker's own corners instead.
    pnp_worst_m: f64,
    pnp_worst_deg: f64,
}

/// The alternative the module does not use: the marker's 6-D pose from its four corners and its
/// size (OpenCV's IPPE for squares), then taken to the floor frame.
fn pnp_pose(
    camera: &CameraModel,
    floor: &FloorRegistration,
    corners: &[nalgebra::Point2<f64>; 4],
) -> Pose {
    use opencv::core::{Point2f, Point3f};
    let h = (THESIS_MARKER_SIDE_M / 2.0) as f32;
    // OpenCV's marker frame: x to the right, y to the top edge, z out of the marker.
    let object: Vector<Point3f> = Vector::from_iter([
        Point3f::new(-h, h, 0.0),
        Point3f::new(h, h, 0.0),
        Point3f::new(h, -h, 0.0),
        Point3f::new(-h, -h, 0.0),
    ]);
    let image: Vector<Point2f> = corners
        .iter()
        .map(|c| Point2f::new(c.x as f32, c.y as f32))
        .collect();
    let k = camera.matrix();
    let k = Mat::from_slice_2d(&k).unwrap();
    let coefficients = camera.distortion.coefficients();
    let d = Mat::from_slice(&coefficients).unwrap();
    let (mut rvec, mut tvec) = (Mat::default(), Mat::default());
    assert!(opencv::calib3d::solve_pnp(
        &object,
        &image,
        &k,
        &d,
        &mut rvec,
        &mut tvec,
        false,
        opencv::calib3d::SOLVEPNP_IPPE_SQUARE
    )
    .unwrap());
    let mut r = Mat::default();
    opencv::calib3d::rodrigues(&rvec, &mut r, &mut Mat::default()).unwrap();
    let r: Vec<f64> = (0..9).map(|i| *r.at::<f64>(i).unwrap()).collect();
    let r = nalgebra::Matrix3::from_row_slice(&r);
    let t = nalgebra::Vector3::new(
        *tvec.at::<f64>(0).unwrap(),
        *tvec.at::<f64>(1).unwrap(),
        *tvec.at::<f64>(2).unwrap(),
    );
    let to_floor = floor.rotation.inverse();
    let centre = to_floor * (t - floor.translation);
    let up = to_floor * (r * nalgebra::Vector3::new(0.0, 1.0, 0.0));
    Pose::new(centre.x, centre.y, (-up.y).atan2(up.x))
}

fn measure(lighting: &Lighting, tuning: Tuning, frames: u64, seed: u64) -> Measured {
    let (camera, floor) = thesis_overhead_camera();
    let synthetic = SyntheticCamera::new(camera).unwrap();
    let mut localiser = localiser(camera, floor, tuning);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut found, mut total, mut worst_m, mut worst_deg) = (0, 0, 0.0f64, 0.0f64);
    let mut foreign = 0;
    let (mut pnp_worst_m, mut pnp_worst_deg) = (0.0f64, 0.0f64);
    for frame in 0..frames {
        let robots = random_robots(&mut rng);
        let image = render(&synthetic, &floor, &robots, lighting, seed * 1000 + frame);
        assert_eq!((image.cols(), image.rows()), (1280, 720));
        let report = localiser.frame(&image).unwrap();
        foreign += report.foreign.len();
        total += robots.len();
        for r in &robots {
            if let Some(m) = report.located.iter().find(|m| m.id == r.marker) {
                found += 1;
                worst_m = worst_m.max(m.pose.position().distance_m(r.pose.position()));
                worst_deg = worst_deg.max(angle_error_deg(m.pose.theta_rad, r.pose.theta_rad));
                let seen = report.detected.iter().find(|d| d.id == r.marker).unwrap();
                let pnp = pnp_pose(&camera, &floor, &seen.corners);
                pnp_worst_m = pnp_worst_m.max(pnp.position().distance_m(r.pose.position()));
                pnp_worst_deg = pnp_worst_deg.max(angle_error_deg(pnp.theta_rad, r.pose.theta_rad));
            }
        }
    }
    Measured {
        found,
        total,
        foreign,
        worst_m,
        worst_deg,
        pnp_worst_m,
        pnp_worst_deg,
    }
}

use opencv::prelude::*;

#[test]
fn every_marker_is_found_within_a_centimetre_and_two_degrees() {
    let mild = Lighting {
        gain_left: 0.6,
        gain_right: 1.0,
        spot: None,
        blur_sigma_px: 0.8,
        noise_sigma: 3.0,
    };
    for (name, lighting) in [("even", Lighting::EVEN), ("gradient", mild)] {
        let m = measure(&lighting, Tuning::Robust, 12, 7);
        println!(
            "{name}: {}/{} markers, worst position error {:.2} mm, worst angle error {:.2} deg",
            m.found,
            m.total,
            m.worst_m * 1000.0,
            m.worst_deg
        );
        assert_eq!(m.found, m.total, "{name}: every marker must be found");
        assert_eq!(m.foreign, 0, "{name}: no misread ids");
        assert!(m.worst_m < 0.01, "{name}: position error {} m", m.worst_m);
        assert!(m.worst_deg < 2.0, "{name}: angle error {} deg", m.worst_deg);
        // Why the module cuts the marker's plane instead of solving the marker's own pose.
        println!(
            "{name}: solvePnP (IPPE square) on the same corners: worst {:.2} mm, {:.2} deg",
            m.pnp_worst_m * 1000.0,
            m.pnp_worst_deg
        );
        assert!(
            m.pnp_worst_m > m.worst_m,
            "the plane cut must be the better choice here"
        );
    }
}

#[test]
fn detection_under_harsh_light_and_blur_stays_above_ninety_percent() {
    let frames = 30;
    let Measured {
        found,
        total,
        foreign,
        worst_m,
        worst_deg,
        ..
    } = measure(&Lighting::HARSH, Tuning::Robust, frames, 11);
    let rate = found as f64 / total as f64;
    let defaults = measure(&Lighting::HARSH, Tuning::OpenCvDefaults, frames, 11);
    let found_default = defaults.found;
    let rate_default = found_default as f64 / total as f64;
    println!(
        "harsh lighting: robust tuning {found}/{total} ({:.1} %), {foreign} misreads, worst {:.2} mm / {:.2} deg; OpenCV defaults {found_default}/{total} ({:.1} %), {} misreads, worst {:.2} mm / {:.2} deg",
        rate * 100.0,
        worst_m * 1000.0,
        worst_deg,
        rate_default * 100.0,
        defaults.foreign,
        defaults.worst_m * 1000.0,
        defaults.worst_deg
    );
    assert!(rate > 0.9, "detection rate {rate}");
    assert!(
        found >= found_default,
        "the robust tuning must not find fewer"
    );
    assert!(
        worst_m < 0.01 && worst_deg < 2.0,
        "{worst_m} m, {worst_deg} deg"
    );
}

fn agv(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_agv"))
        .args(args)
        .output()
        .unwrap();
    if !out.status.success() {
        panic!(
            "agv {args:?} failed: {}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    out
}

fn write_png(path: &Path, image: &Mat) {
    assert!(imgcodecs::imwrite(path, image, &Vector::new()).unwrap());
}

#[test]
fn calibration_from_rendered_chessboards_recovers_the_intrinsics_within_two_percent() {
    let (camera, _) = thesis_overhead_camera();
    let synthetic = SyntheticCamera::new(camera).unwrap();
    let dir = scratch("calibrate");
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let square_m = 0.025;
    for view in 0..14 {
        // The 9x6 board held 0.6 to 0.9 m from the lens, tilted up to about 35 degrees, anywhere
        // in the frame.
        let tilt = nalgebra::Rotation3::from_euler_angles(
            rng.random_range(-0.6..0.6),
            rng.random_range(-0.6..0.6),
            rng.random_range(-0.4..0.4),
        );
        let depth = rng.random_range(0.6..0.9);
        let centre = nalgebra::Vector3::new(
            rng.random_range(-0.25..0.25) * depth,
            rng.random_range(-0.12..0.12) * depth,
            depth,
        );
        // Board origin so the board's centre lands at `centre`.
        let middle = tilt * nalgebra::Vector3::new(4.0 * square_m, 2.5 * square_m, 0.0);
        let pose = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::from(centre - middle),
            nalgebra::UnitQuaternion::from_rotation_matrix(&tilt),
        );
        let board = chessboard_plane(9, 6, square_m, &pose).unwrap();
        let image = synthetic
            .render(&[board], 120, &Lighting::EVEN, view)
            .unwrap();
        write_png(&dir.join(format!("view_{view:02}.png")), &image);
    }
    let yaml = dir.join("camera.yaml");
    let out = agv(&[
        "calibrate",
        "--images",
        dir.to_str().unwrap(),
        "--board",
        "9x6",
        "--square-mm",
        "25",
        "-o",
        yaml.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("reprojection error"), "{stdout}");
    let found = calibration::read_camera(&yaml).unwrap();
    for (name, got, truth) in [
        ("fx", found.fx, camera.fx),
        ("fy", found.fy, camera.fy),
        ("cx", found.cx, camera.cx),
        ("cy", found.cy, camera.cy),
    ] {
        let error = (got - truth).abs() / truth;
        println!(
            "{name}: {got:.2} against {truth:.2} ({:.3} %)",
            error * 100.0
        );
        assert!(error < 0.02, "{name} {got} against {truth}");
    }
    assert_eq!((found.width, found.height), (1280, 720));
    assert!(
        (found.distortion.k1 - camera.distortion.k1).abs() < 0.03,
        "{:?}",
        found.distortion
    );
}

#[test]
fn floor_registration_from_floor_markers_places_the_camera() {
    let (camera, floor) = thesis_overhead_camera();
    let synthetic = SyntheticCamera::new(camera).unwrap();
    let dir = scratch("register");
    // Four markers (ids 0 to 3) flat on the floor near its corners, no robots.
    let at = [(0.15, 0.15), (1.58, 0.15), (1.58, 1.08), (0.15, 1.08)];
    let mut planes = vec![floor_plane(&floor, SHOP_FLOOR_M.0, SHOP_FLOOR_M.1).unwrap()];
    for (id, &(x, y)) in at.iter().enumerate() {
        let look = RobotLook {
            marker: id as u32,
            pose: Pose::new(x, y, 0.3 * id as f64),
            side_m: 0.1,
            border_m: 0.016,
            height_m: 0.0005,
        };
        planes.extend(
            robot_planes(&floor, Dictionary::DEFAULT, &look)
                .unwrap()
                .into_iter()
                .skip(1),
        );
    }
    let image = synthetic.render(&planes, 90, &Lighting::EVEN, 1).unwrap();
    write_png(&dir.join("floor.png"), &image);
    calibration::write_camera(&dir.join("camera.yaml"), &camera, 0.0).unwrap();
    let mut points = String::new();
    for (id, (x, y)) in at.iter().enumerate() {
        points += &format!("[[marker]]\nid = {id}\nmap_m = [{x}, {y}]\n\n");
    }
    std::fs::write(dir.join("points.toml"), points).unwrap();
    let out = agv(&[
        "register-floor",
        "--calibration",
        dir.join("camera.yaml").to_str().unwrap(),
        "--points",
        dir.join("points.toml").to_str().unwrap(),
        "--image",
        dir.join("floor.png").to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}");
    let found = calibration::read_floor(&dir.join("floor.yaml")).unwrap();
    let error = (found.camera_centre() - floor.camera_centre()).norm();
    println!("camera centre off by {:.2} mm", error * 1000.0);
    assert!(
        error < 0.01,
        "camera centre {} against {}",
        found.camera_centre(),
        floor.camera_centre()
    );
    // A point the registration never saw lands where it should on the floor.
    let probe = Point::new(0.9, 0.4);
    let pixel = floor.project(&camera, probe, 0.0).unwrap();
    let (back, _) = found.pixel_to_map(&camera, pixel, 0.0).unwrap();
    assert!(back.distance_m(probe) < 0.005, "{back:?}");
    // The same from pixels listed by hand, clicked a third of a pixel off.
    let mut listed = String::new();
    for (i, (x, y)) in [
        (0.0, 0.0),
        (1.73, 0.0),
        (1.73, 1.23),
        (0.0, 1.23),
        (0.9, 0.6),
        (0.4, 1.0),
    ]
    .iter()
    .enumerate()
    {
        let p = floor.project(&camera, Point::new(*x, *y), 0.0).unwrap();
        let e = if i % 2 == 0 { 0.33 } else { -0.33 };
        listed += &format!(
            "[[point]]\npixel = [{}, {}]\nmap_m = [{x}, {y}]\n\n",
            p.x + e,
            p.y - e
        );
    }
    std::fs::write(dir.join("listed.toml"), listed).unwrap();
    agv(&[
        "register-floor",
        "--calibration",
        dir.join("camera.yaml").to_str().unwrap(),
        "--points",
        dir.join("listed.toml").to_str().unwrap(),
        "-o",
        dir.join("listed.yaml").to_str().unwrap(),
    ]);
    let from_listed = calibration::read_floor(&dir.join("listed.yaml")).unwrap();
    let error = (from_listed.camera_centre() - floor.camera_centre()).norm();
    let (back, _) = from_listed
        .pixel_to_map(&camera, pixel, MARKER_HEIGHT_M)
        .unwrap();
    let (truth, _) = floor.pixel_to_map(&camera, pixel, MARKER_HEIGHT_M).unwrap();
    println!(
        "from listed points: camera centre off by {:.2} mm, a point on the robots' plane by {:.2} mm",
        error * 1000.0,
        back.distance_m(truth) * 1000.0
    );
    assert!(error < 0.01, "{error} m");
    assert!(back.distance_m(truth) < 0.003, "{back:?} against {truth:?}");
    // A camera file with a transposed matrix, or no size, names the field.
    let yaml = |k: &str, width: i32| {
        format!("%YAML:1.0\n---\nimage_width: {width}\nimage_height: 720\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ {k} ]\ndistortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n")
    };
    std::fs::write(
        dir.join("transposed.yaml"),
        yaml("880., 0., 0., 0., 882., 0., 636.2, 362.7, 1.", 1280),
    )
    .unwrap();
    let err = calibration::read_camera(&dir.join("transposed.yaml"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("field camera_matrix: expected [fx 0 cx; 0 fy cy; 0 0 1]"),
        "{err}"
    );
    std::fs::write(
        dir.join("sizeless.yaml"),
        yaml("880., 0., 636.2, 0., 882., 362.7, 0., 0., 1.", -5),
    )
    .unwrap();
    let err = calibration::read_camera(&dir.join("sizeless.yaml"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("field image_width: expected a positive number of pixels, found -5"),
        "{err}"
    );
    std::fs::write(
        dir.join("good.yaml"),
        yaml("880., 0., 636.2, 0., 882., 362.7, 0., 0., 1.", 1280),
    )
    .unwrap();
    assert_eq!(
        calibration::read_camera(&dir.join("good.yaml")).unwrap().fx,
        880.0
    );
    // A bad reference file names its line.
    std::fs::write(dir.join("bad.toml"), "[[marker]]\nid = 0\nmap_m = [0.1]\n").unwrap();
    let bad = Command::new(env!("CARGO_BIN_EXE_agv"))
        .args(["register-floor", "--calibration"])
        .arg(dir.join("camera.yaml"))
        .arg("--points")
        .arg(dir.join("bad.toml"))
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(stderr.contains("bad.toml:3"), "{stderr}");
    clean_up(&dir);
}

/// Robot 23 drives along x, turns a quarter to face down the map (-90 degrees), drives on;
/// 33 and 43 wait at their places.
fn driven_path() -> Vec<Pose> {
    let mut path = Vec::new();
    for i in 0..12 {
        path.push(Pose::new(0.3 + 0.075 * f64::from(i), 0.3, 0.0));
    }
    for i in 1..=6 {
        path.push(Pose::new(1.125, 0.3, -f64::from(i) * 15f64.to_radians()));
    }
    for i in 1..=8 {
        path.push(Pose::new(
            1.125,
            0.3 + 0.08 * f64::from(i),
            -std::f64::consts::FRAC_PI_2,
        ));
    }
    path
}

/// The frames of [`driven_path`], with robots 33 and 43 standing still.
fn path_frames(synthetic: &SyntheticCamera, floor: &FloorRegistration, path: &[Pose]) -> Vec<Mat> {
    let still = [
        robot(33, Pose::new(0.4, 1.0, std::f64::consts::FRAC_PI_2)),
        robot(43, Pose::new(1.5, 1.0, 3.0)),
    ];
    path.iter()
        .enumerate()
        .map(|(i, pose)| {
            let mut robots = vec![robot(23, *pose)];
            robots.extend(still.iter().map(|r| robot(r.marker, r.pose)));
            render(synthetic, floor, &robots, &Lighting::EVEN, i as u64)
        })
        .collect()
}

#[test]
fn localise_reads_a_video_file_and_prints_each_packet() {
    use opencv::videoio;
    let (camera, floor) = thesis_overhead_camera();
    let synthetic = SyntheticCamera::new(camera).unwrap();
    let dir = scratch("video");
    let path = driven_path();
    // Motion-JPEG in AVI, with OpenCV's own encoder: no codec library needed.
    let video = dir.join("drive.avi");
    let fourcc = videoio::VideoWriter::fourcc('M', 'J', 'P', 'G').unwrap();
    let mut writer = videoio::VideoWriter::new_with_backend(
        &video,
        videoio::CAP_OPENCV_MJPEG,
        fourcc,
        6.0,
        opencv::core::Size::new(1280, 720),
        true,
    )
    .unwrap();
    assert!(writer.is_opened().unwrap());
    for gray in path_frames(&synthetic, &floor, &path) {
        let mut bgr = Mat::default();
        opencv::imgproc::cvt_color(&gray, &mut bgr, opencv::imgproc::COLOR_GRAY2BGR, 0).unwrap();
        writer.write(&bgr).unwrap();
    }
    writer.release().unwrap();
    calibration::write_camera(&dir.join("camera.yaml"), &camera, 0.0).unwrap();
    calibration::write_floor(&dir.join("floor.yaml"), &floor, 0.0, 4).unwrap();
    let out = agv(&[
        "localise",
        "--video",
        video.to_str().unwrap(),
        "--calibration",
        dir.join("camera.yaml").to_str().unwrap(),
        "--marker-height-cm",
        "9",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let packets: Vec<&str> = stdout.lines().collect();
    assert_eq!(packets.len(), path.len(), "one packet a frame:\n{stdout}");
    let mut worst_m = 0.0f64;
    for (line, truth) in packets.iter().zip(&path) {
        let Ok(Inbound::Localisation(markers)) = wire::decode(line.as_bytes(), None) else {
            panic!("not a Fig. 3.8 packet: {line}");
        };
        let (_, seen) = markers
            .iter()
            .find(|m| m.0 == 23)
            .expect("robot 23 in every frame");
        worst_m = worst_m.max(seen.position().distance_m(truth.position()));
        assert!(
            angle_error_deg(seen.theta_rad, truth.theta_rad) < 2.0,
            "{line}"
        );
    }
    println!(
        "video (motion JPEG): {} frames, worst {:.2} mm",
        path.len(),
        worst_m * 1000.0
    );
    assert!(worst_m < 0.01, "{worst_m} m");
    // A calibration made at another resolution is refused, not used.
    let other = CameraModel {
        width: 640,
        height: 360,
        ..camera
    };
    calibration::write_camera(&dir.join("other.yaml"), &other, 0.0).unwrap();
    calibration::write_floor(&dir.join("floor.yaml"), &floor, 0.0, 4).unwrap();
    let refused = Command::new(env!("CARGO_BIN_EXE_agv"))
        .args(["localise", "--video"])
        .arg(&video)
        .arg("--calibration")
        .arg(dir.join("other.yaml"))
        .arg("--floor")
        .arg(dir.join("floor.yaml"))
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(
        stderr.contains("the frame is 1280x720 but") && stderr.contains("is for 640x360"),
        "{stderr}"
    );
    assert!(
        refused.stdout.is_empty(),
        "nothing sent or printed before the refusal"
    );
    clean_up(&dir);
}

#[test]
fn localise_over_udp_gives_the_central_the_path_the_robot_drove() {
    let (camera, floor) = thesis_overhead_camera();
    let synthetic = SyntheticCamera::new(camera).unwrap();
    let dir = scratch("e2e");
    let frames = dir.join("frames");
    std::fs::create_dir_all(&frames).unwrap();
    let path = driven_path();
    for (i, image) in path_frames(&synthetic, &floor, &path).iter().enumerate() {
        write_png(&frames.join(format!("frame_{i:03}.png")), image);
    }
    calibration::write_camera(&dir.join("camera.yaml"), &camera, 0.0).unwrap();
    calibration::write_floor(&dir.join("floor.yaml"), &floor, 0.0, 4).unwrap();

    let central_socket = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let robot_control_socket = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let send = format!(
        "127.0.0.1:{},{}",
        central_socket.local_addr().unwrap().port(),
        robot_control_socket.local_addr().unwrap().port()
    );
    let debug = dir.join("debug");
    let out = agv(&[
        "localise",
        "--images",
        frames.to_str().unwrap(),
        "--calibration",
        dir.join("camera.yaml").to_str().unwrap(),
        "--markers",
        "23,33,43",
        "--dictionary",
        "4x4_50",
        "--send",
        &send,
        "--rate-ms",
        "20",
        "--marker-height-cm",
        "9",
        "--debug-out",
        debug.to_str().unwrap(),
        "--quiet",
    ]);
    println!("{}", String::from_utf8_lossy(&out.stderr));

    let receive_all = |socket: &std::net::UdpSocket| {
        socket
            .set_read_timeout(Some(std::time::Duration::from_millis(500)))
            .unwrap();
        let mut datagrams = Vec::new();
        let mut buf = [0u8; 2048];
        while let Ok(n) = socket.recv(&mut buf) {
            datagrams.push(buf[..n].to_vec());
        }
        datagrams
    };
    let to_central = receive_all(&central_socket);
    let to_robot_control = receive_all(&robot_control_socket);
    assert_eq!(to_central.len(), path.len(), "one packet a frame");
    assert_eq!(
        to_central, to_robot_control,
        "both modules get the same packets"
    );

    // The central's own receive path: fleet file, marker-to-robot mapping, pose in the track.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = load_fleet_config(&root.join("missions/fleet/loopback.toml")).unwrap();
    let (mission, map) =
        agv_supervisor::mission::load_mission(&root.join("missions/test-a.toml"), None).unwrap();
    let mut central = CentralNode::new(config, map, &mission, 1).unwrap();
    let mut worst_m = 0.0f64;
    let mut worst_deg = 0.0f64;
    for (i, (datagram, truth)) in to_central.iter().zip(&path).enumerate() {
        let Ok(Inbound::Localisation(markers)) = wire::decode(datagram, None) else {
            panic!("frame {i}: not a localisation packet");
        };
        assert_eq!(
            markers.iter().map(|m| m.0).collect::<Vec<_>>(),
            vec![23, 33, 43]
        );
        central.receive(datagram, i as f64 * 0.17);
        let seen = central.central.robots()[0].pose;
        worst_m = worst_m.max(seen.position().distance_m(truth.position()));
        worst_deg = worst_deg.max(angle_error_deg(seen.theta_rad, truth.theta_rad));
    }
    println!(
        "path of {} frames: worst {:.2} mm, {:.2} deg; localisations {}",
        path.len(),
        worst_m * 1000.0,
        worst_deg,
        central.stats.localisations
    );
    assert_eq!(central.stats.localisations, 3 * path.len() as u64);
    assert_eq!(central.stats.malformed, 0);
    assert!(
        worst_m < 0.01 && worst_deg < 2.0,
        "{worst_m} m, {worst_deg} deg"
    );
    let annotated: Vec<_> = std::fs::read_dir(&debug).unwrap().collect();
    assert_eq!(annotated.len(), path.len(), "one annotated PNG a frame");
    clean_up(&dir);
}

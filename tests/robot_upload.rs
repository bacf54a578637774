//! Robots as they are stored: `PUT /v1/arms/{name}` with the description folder as a `.tar.gz`
//! or `.zip` (meshes under their relative paths, `package://` resolved by package folder), and
//! `eyrie robot check` on the same folder. The robot is written by the test (a base plate, an
//! upper arm and a forearm as STL boxes), so every expected value is known: the stored meshes
//! are the packed files byte for byte, the named pose "down" swings the forearm through the base
//! plate. Bad archives (a bomb, `../`, a link, a size that lies, a missing mesh, too large a
//! body) are each a 4xx naming what and where, within a bounded time.

mod api_support;

use std::io::Write;
use std::time::{Duration, Instant};

use api_support::{app_with, config, get, send_raw};
use axum::http::{Method, StatusCode};
use base64::Engine;
use eyrie::api::ServiceConfig;

/// A binary STL of a box of `size` (m) centred at the origin: 12 triangles.
fn stl_box(size: [f32; 3]) -> Vec<u8> {
    let h = size.map(|s| s / 2.0);
    let c = |i: usize| {
        [
            if i & 1 == 0 { -h[0] } else { h[0] },
            if i & 2 == 0 { -h[1] } else { h[1] },
            if i & 4 == 0 { -h[2] } else { h[2] },
        ]
    };
    let faces = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]];
    let mut out = vec![0u8; 80];
    out.extend(12u32.to_le_bytes());
    for f in faces {
        for tri in [[f[0], f[1], f[2]], [f[0], f[2], f[3]]] {
            out.extend([0f32; 3].iter().flat_map(|x| x.to_le_bytes()));
            for v in tri {
                out.extend(c(v).iter().flat_map(|x| x.to_le_bytes()));
            }
            out.extend([0u8; 2]);
        }
    }
    out
}

const URDF: &str = r#"<robot name="plate_arm">
  <link name="base"><collision><geometry><mesh filename="package://plate_arm/meshes/base.stl"/></geometry></collision></link>
  <link name="upper"><collision><origin xyz="0 0 0.075"/><geometry><mesh filename="../meshes/upper.stl"/></geometry></collision></link>
  <link name="fore"><collision><origin xyz="0 0 0.25"/><geometry><box size="0.05 0.05 0.5"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="2" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0 0 0.15"/><axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" velocity="1.5" effort="1"/></joint>
</robot>"#;

const SRDF: &str = r#"<robot name="plate_arm"><group name="arm"><chain base_link="base" tip_link="fore"/></group>
  <group_state name="down" group="arm"><joint name="j1" value="0"/><joint name="j2" value="2.5"/></group_state>
  <group_state name="up" group="arm"><joint name="j1" value="1"/><joint name="j2" value="0.3"/></group_state>
</robot>"#;

/// The description folder: `(path, bytes)`.
fn files() -> Vec<(String, Vec<u8>)> {
    vec![
        ("plate_arm/package.xml".into(), b"<package><name>plate_arm</name></package>".to_vec()),
        ("plate_arm/urdf/plate_arm.urdf".into(), URDF.as_bytes().to_vec()),
        ("plate_arm/srdf/plate_arm.srdf".into(), SRDF.as_bytes().to_vec()),
        ("plate_arm/meshes/base.stl".into(), stl_box([0.6, 0.6, 0.1])),
        ("plate_arm/meshes/upper.stl".into(), stl_box([0.06, 0.06, 0.15])),
        ("plate_arm/meshes/visual.png".into(), vec![7; 1000]),
    ]
}

fn tar_header(path: &[u8], size: u64, kind: tar::EntryType) -> tar::Header {
    let mut h = tar::Header::new_ustar();
    h.as_mut_bytes()[..path.len()].copy_from_slice(path);
    h.set_size(size);
    h.set_mode(0o644);
    h.set_entry_type(kind);
    h.set_cksum();
    h
}

/// A tar of `files`; names are written as given (even `../`).
fn tar(files: &[(String, Vec<u8>)]) -> Vec<u8> {
    let mut b = tar::Builder::new(Vec::new());
    for (path, data) in files {
        b.append(&tar_header(path.as_bytes(), data.len() as u64, tar::EntryType::Regular), data.as_slice()).unwrap();
    }
    b.into_inner().unwrap()
}

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    e.write_all(bytes).unwrap();
    e.finish().unwrap()
}

fn zip(files: &[(String, Vec<u8>)]) -> Vec<u8> {
    let mut w = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for (path, data) in files {
        w.start_file(path.as_str(), options).unwrap();
        w.write_all(data).unwrap();
    }
    w.finish().unwrap().into_inner()
}

async fn put(config: ServiceConfig, uri: &str, content_type: &str, body: Vec<u8>) -> api_support::Answer {
    let (_, app) = app_with(config);
    send_raw(&app, Method::PUT, uri, Some(content_type), body).await
}

#[tokio::test]
async fn a_tar_gz_and_a_zip_of_the_folder_register_with_their_meshes_byte_for_byte() {
    for (kind, body) in [("application/gzip", gzip(&tar(&files()))), ("application/zip", zip(&files()))] {
        let (_, app) = app_with(config(1, 4));
        let put = send_raw(&app, Method::PUT, "/v1/arms/plate?group=arm", Some(kind), body).await;
        assert_eq!(put.status, StatusCode::CREATED, "{kind}: {}", put.text);
        assert_eq!(put.body["joint_names"], serde_json::json!(["j1", "j2"]));
        assert_eq!(put.body["collision_links"], serde_json::json!(["base", "upper", "fore"]));
        let stored = get(&app, "/v1/arms/plate").await;
        let meshes = &stored.body["arm"]["meshes"];
        let decode = |k: &str| base64::engine::general_purpose::STANDARD.decode(meshes[k].as_str().unwrap()).unwrap();
        // `package://plate_arm/...` found in the folder named by package.xml, `../meshes/...`
        // relative to the URDF's folder; the visual file is not carried.
        assert_eq!(decode("package://plate_arm/meshes/base.stl"), stl_box([0.6, 0.6, 0.1]));
        assert_eq!(decode("../meshes/upper.stl"), stl_box([0.06, 0.06, 0.15]));
        assert_eq!(meshes.as_object().unwrap().len(), 2);
        assert_eq!(stored.body["arm"]["srdf"], SRDF);
    }
}

#[tokio::test]
async fn an_archive_bomb_is_refused_quickly_naming_the_bound() {
    // 64 MiB of zeros packs to about 64 KiB: past 100 times the body plus 1 MiB.
    let mut all = files();
    all.push(("plate_arm/meshes/zeros.stl".into(), vec![0; 64 << 20]));
    let body = gzip(&tar(&all));
    assert!(body.len() < 1 << 20, "{}", body.len());
    let started = Instant::now();
    let answer = put(config(1, 4), "/v1/arms/bomb", "application/gzip", body).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", answer.text);
    assert_eq!(answer.field(), "archive");
    assert!(answer.body["error"]["message"].as_str().unwrap().contains("unpacks to more than"), "{}", answer.text);
    assert!(started.elapsed() < Duration::from_secs(20));
    // A zip whose entries declare more than the bound is refused before reading them.
    let zipped = zip(&all);
    let answer = put(config(1, 4), "/v1/arms/bomb", "application/zip", zipped).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", answer.text);
    assert!(answer.text.contains("unpacks to more than"), "{}", answer.text);
}

#[tokio::test]
async fn escaping_paths_links_and_duplicates_are_refused_naming_the_entry() {
    let mut escaping = files();
    escaping.push(("plate_arm/../../evil.stl".into(), vec![1; 10]));
    let answer = put(config(1, 4), "/v1/arms/x", "application/gzip", gzip(&tar(&escaping))).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", answer.text);
    assert_eq!(answer.field(), "archive[\"plate_arm/../../evil.stl\"]");
    assert!(answer.text.contains("escapes the archive"), "{}", answer.text);

    let mut link = tar(&files());
    link.truncate(link.len() - 1024); // the two closing zero blocks
    let mut b = tar::Builder::new(link);
    let h = tar_header(b"plate_arm/meshes/fore.stl", 0, tar::EntryType::Symlink);
    b.append(&h, std::io::empty()).unwrap();
    let answer = put(config(1, 4), "/v1/arms/x", "application/x-tar", b.into_inner().unwrap()).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", answer.text);
    assert_eq!(answer.field(), "archive[\"plate_arm/meshes/fore.stl\"]");
    assert!(answer.text.contains("is a link"), "{}", answer.text);

    let mut twice = files();
    twice.push(("plate_arm/./meshes/base.stl".into(), vec![1; 10]));
    let answer = put(config(1, 4), "/v1/arms/x", "application/zip", zip(&twice)).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", answer.text);
    assert!(answer.text.contains("second entry named"), "{}", answer.text);
}

#[tokio::test]
async fn a_mesh_that_lies_about_its_size_and_a_missing_mesh_are_refused_naming_the_file() {
    // The tar header says 5,000 bytes; the archive ends after 684.
    let mut lying = tar(&files()[..3]);
    lying.truncate(lying.len() - 1024);
    lying.extend(tar_header(b"plate_arm/meshes/base.stl", 5000, tar::EntryType::Regular).as_bytes());
    lying.extend(&stl_box([0.6, 0.6, 0.1]));
    let answer = put(config(1, 4), "/v1/arms/x", "application/x-tar", lying).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", answer.text);
    assert_eq!(answer.field(), "archive[\"plate_arm/meshes/base.stl\"]");

    // The STL's own header claims a million triangles in a 684-byte file.
    let mut claims = files();
    let mut stl = stl_box([0.6, 0.6, 0.1]);
    stl[80..84].copy_from_slice(&1_000_000u32.to_le_bytes());
    claims[3].1 = stl;
    let answer = put(config(1, 4), "/v1/arms/x?group=arm", "application/gzip", gzip(&tar(&claims))).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", answer.text);
    assert!(answer.text.contains("base.stl"), "{}", answer.text);

    let missing: Vec<_> = files().into_iter().filter(|(p, _)| !p.ends_with("upper.stl")).collect();
    let answer = put(config(1, 4), "/v1/arms/x", "application/gzip", gzip(&tar(&missing))).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", answer.text);
    let field = answer.field();
    assert!(field.contains("link \"upper\"") && field.contains("../meshes/upper.stl"), "{}", answer.text);
    assert!(answer.text.contains("plate_arm/meshes/upper.stl"), "{}", answer.text);
}

#[tokio::test]
async fn the_robot_upload_limit_is_its_own_and_the_plan_limit_stays() {
    let body = gzip(&tar(&files()));
    let small = ServiceConfig { max_body_bytes: 256, max_robot_upload_bytes: body.len() + 10, ..config(1, 4) };
    let answer = put(small.clone(), "/v1/arms/plate?group=arm", "application/gzip", body.clone()).await;
    assert_eq!(answer.status, StatusCode::CREATED, "{}", answer.text);
    let tight = ServiceConfig { max_robot_upload_bytes: body.len() - 1, ..small.clone() };
    let answer = put(tight, "/v1/arms/plate", "application/gzip", body).await;
    assert_eq!(answer.status, StatusCode::PAYLOAD_TOO_LARGE, "{}", answer.text);
    assert_eq!(answer.code(), "PAYLOAD_TOO_LARGE");
    let json = serde_json::to_vec(&serde_json::json!({"urdf": URDF})).unwrap();
    let answer = put(small, "/v1/arms/plate", "application/json", json).await;
    assert_eq!(answer.status, StatusCode::PAYLOAD_TOO_LARGE, "{}", answer.text);
}

fn eyrie(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_eyrie")).args(args).output().expect("eyrie runs")
}

fn folder() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("eyrie-robot-check-{}", std::process::id()));
    for (path, data) in files() {
        let p = dir.join(path);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, data).unwrap();
    }
    dir
}

#[test]
fn robot_check_prints_the_chain_and_the_pair_the_named_pose_drives_through_the_plate() {
    let dir = folder();
    let root = dir.join("plate_arm");
    let out = eyrie(&["robot", "check", root.to_str().unwrap(), "--group", "arm"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("robot name is: plate_arm"), "{text}");
    assert!(text.contains("j2") && text.contains("revolute"), "{text}");

    let urdf = root.join("urdf/plate_arm.urdf");
    let out = eyrie(&["robot", "check", urdf.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["joints"][1]["name"], "j2");
    assert_eq!(report["joints"][1]["lower"], -2.6);
    assert_eq!(report["joints"][1]["velocity"], 1.5);
    assert_eq!(report["collision_bodies"].as_array().unwrap().len(), 3);
    let poses = report["poses"].as_array().unwrap();
    let named = |n: &str| poses.iter().find(|p| p["name"] == n).unwrap_or_else(|| panic!("no pose {n}: {report}"));
    assert_eq!(named("zero")["in_collision"].as_array().unwrap().len(), 0);
    assert_eq!(named("up")["in_collision"].as_array().unwrap().len(), 0);
    // At j2 = 2.5 rad the forearm points 37° below the horizontal: through the plate.
    let down = named("down")["in_collision"].as_array().unwrap();
    assert_eq!(down.len(), 1, "{report}");
    assert_eq!((down[0]["link"].as_str(), down[0]["other"].as_str()), (Some("base"), Some("fore")));
    assert!(down[0]["distance"].as_f64().unwrap() < 0.0);

    let archive = dir.join("plate_arm.tar.gz");
    std::fs::write(&archive, gzip(&tar(&files()))).unwrap();
    assert!(eyrie(&["robot", "check", archive.to_str().unwrap()]).status.success());

    std::fs::remove_file(root.join("meshes/upper.stl")).unwrap();
    let out = eyrie(&["robot", "check", root.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("upper.stl"));
    std::fs::remove_dir_all(&dir).unwrap();
}

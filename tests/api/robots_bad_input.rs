//! Bad robot descriptions through `PUT /v1/arms/{name}`, as JSON and packed as `.tar.gz` and
//! `.zip` folders: a link with two parents, a joint loop, a mimic loop, prismatic joints with
//! infinite, missing or NaN limits, a joint naming a missing link, two roots, an empty robot,
//! a zero or absurd `<mesh scale>`. Each is a `422 INVALID_REQUEST` whose message names the
//! joint or link and says what ROS (urdfdom, MoveIt) does, answered within a bounded time,
//! never a 500; the server registers a good robot afterwards.

use crate::api_support;

use std::io::Write;
use std::time::Duration;

use api_support::{app_with, config, get, send_raw};
use axum::Router;
use axum::http::{Method, StatusCode};

/// Longest time one refusal may take.
const ANSWER_WITHIN: Duration = Duration::from_secs(20);

/// A revolute joint `name` from `parent` to `child`, with `extra` inside.
fn joint(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
         <axis xyz=\"0 0 1\"/>{extra}</joint>"
    )
}

const LIMIT: &str = "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/>";

fn links(names: &[&str]) -> String {
    names.iter().map(|n| format!("<link name=\"{n}\"/>")).collect()
}

fn robot(body: &str) -> String {
    format!("<robot name=\"bad\">{body}</robot>")
}

/// A URDF whose link `a` carries `m.stl` with `<mesh scale>`.
fn mesh_scaled(scale: &str) -> String {
    robot(&format!(
        "<link name=\"a\"/><link name=\"b\"><collision><geometry><mesh filename=\"package://bad/meshes/m.stl\" \
         scale=\"{scale}\"/></geometry></collision></link>{}",
        joint("j1", "revolute", "a", "b", LIMIT)
    ))
}

/// `(what, URDF, words the message must hold)`.
fn cases() -> Vec<(&'static str, String, Vec<&'static str>)> {
    vec![
        (
            "a link with two parents",
            robot(&format!(
                "{}{}{}",
                links(&["a", "b", "c"]),
                joint("j1", "revolute", "a", "c", LIMIT),
                joint("j2", "revolute", "b", "c", LIMIT)
            )),
            vec!["\"c\"", "\"j1\"", "\"j2\"", "urdfdom"],
        ),
        (
            "a joint loop (no root)",
            robot(&format!(
                "{}{}{}",
                links(&["a", "b"]),
                joint("j1", "revolute", "a", "b", LIMIT),
                joint("j2", "revolute", "b", "a", LIMIT)
            )),
            vec!["loop", "\"j1\"", "\"j2\"", "urdfdom"],
        ),
        (
            "a joint loop beside a root",
            robot(&format!(
                "{}{}{}",
                links(&["r", "a", "b"]),
                joint("j1", "revolute", "a", "b", LIMIT),
                joint("j2", "revolute", "b", "a", LIMIT)
            )),
            vec!["loop", "urdfdom"],
        ),
        (
            "a joint that is its own parent",
            robot(&format!("{}{}", links(&["a", "b"]), joint("j1", "revolute", "a", "a", LIMIT))),
            vec!["\"j1\"", "\"a\"", "urdfdom"],
        ),
        (
            "a mimic loop",
            robot(&format!(
                "{}{}{}",
                links(&["a", "b", "c"]),
                joint("j1", "revolute", "a", "b", &format!("{LIMIT}<mimic joint=\"j2\"/>")),
                joint("j2", "revolute", "b", "c", &format!("{LIMIT}<mimic joint=\"j1\"/>"))
            )),
            vec!["mimic loop", "j1 -> j2 -> j1", "MoveIt"],
        ),
        (
            "a prismatic joint with an infinite limit",
            robot(&format!(
                "{}{}",
                links(&["a", "b"]),
                joint("slide", "prismatic", "a", "b", "<limit lower=\"0\" upper=\"inf\" velocity=\"1\" effort=\"1\"/>")
            )),
            vec!["\"slide\"", "prismatic", "MoveIt"],
        ),
        (
            "a prismatic joint without limits",
            robot(&format!("{}{}", links(&["a", "b"]), joint("slide", "prismatic", "a", "b", ""))),
            vec!["\"slide\"", "prismatic", "urdfdom"],
        ),
        (
            "a prismatic joint with a NaN limit",
            robot(&format!(
                "{}{}",
                links(&["a", "b"]),
                joint(
                    "slide",
                    "prismatic",
                    "a",
                    "b",
                    "<limit lower=\"NaN\" upper=\"0.5\" velocity=\"1\" effort=\"1\"/>"
                )
            )),
            vec!["\"slide\"", "NaN", "MoveIt"],
        ),
        (
            "a joint whose child link is missing",
            robot(&format!("{}{}", links(&["a"]), joint("j1", "revolute", "a", "ghost", LIMIT))),
            vec!["\"j1\"", "\"ghost\"", "urdfdom"],
        ),
        (
            "a joint whose parent link is missing",
            robot(&format!("{}{}", links(&["b"]), joint("j1", "revolute", "ghost", "b", LIMIT))),
            vec!["\"j1\"", "\"ghost\"", "urdfdom"],
        ),
        (
            "two roots",
            robot(&format!("{}{}", links(&["a", "b", "stray"]), joint("j1", "revolute", "a", "b", LIMIT))),
            vec!["root", "stray", "urdfdom"],
        ),
        ("an empty robot", robot(""), vec!["no <link>", "urdfdom"]),
        ("a zero mesh scale", mesh_scaled("1 0 1"), vec!["link \"b\"", "m.stl", "scale", "urdfdom"]),
        ("an absurd mesh scale", mesh_scaled("1e4 1e4 1e4"), vec!["link \"b\"", "m.stl", "scale", "urdfdom"]),
        ("a vanishing mesh scale", mesh_scaled("1e-9 1 1"), vec!["link \"b\"", "m.stl", "scale"]),
    ]
}

/// A binary STL of a 0.1 m tetrahedron.
fn stl() -> Vec<u8> {
    let v = [[0f32, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]];
    let faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    let mut out = vec![0u8; 80];
    out.extend(4u32.to_le_bytes());
    for f in faces {
        out.extend([0f32; 3].iter().flat_map(|x| x.to_le_bytes()));
        for k in f {
            out.extend(v[k].iter().flat_map(|x| x.to_le_bytes()));
        }
        out.extend([0u8; 2]);
    }
    out
}

/// The description folder of `urdf`: the URDF, a package.xml and the mesh.
fn folder(urdf: &str) -> Vec<(String, Vec<u8>)> {
    vec![
        ("bad/package.xml".into(), b"<package><name>bad</name></package>".to_vec()),
        ("bad/urdf/bad.urdf".into(), urdf.as_bytes().to_vec()),
        ("bad/meshes/m.stl".into(), stl()),
    ]
}

fn tar_gz(files: &[(String, Vec<u8>)]) -> Vec<u8> {
    let mut b = tar::Builder::new(Vec::new());
    for (path, data) in files {
        let mut h = tar::Header::new_ustar();
        h.set_size(data.len() as u64);
        h.set_mode(0o644);
        b.append_data(&mut h, path, data.as_slice()).unwrap();
    }
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    e.write_all(&b.into_inner().unwrap()).unwrap();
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

/// `PUT /v1/arms/bad` with `body`, answered within [`ANSWER_WITHIN`].
async fn put(app: &Router, content_type: &str, body: Vec<u8>) -> api_support::Answer {
    tokio::time::timeout(ANSWER_WITHIN, send_raw(app, Method::PUT, "/v1/arms/bad", Some(content_type), body))
        .await
        .expect("answered within the bound, no hang")
}

fn check_refusal(what: &str, how: &str, answer: &api_support::Answer, words: &[&str]) {
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{what} ({how}): {}", answer.text);
    assert_eq!(answer.code(), "INVALID_REQUEST", "{what} ({how}): {}", answer.text);
    assert!(!answer.field().is_empty(), "{what} ({how}): a field is named: {}", answer.text);
    let message = answer.body["error"]["message"].as_str().unwrap_or_default();
    for w in words {
        assert!(message.contains(w), "{what} ({how}): the message should hold {w:?}: {message}");
    }
}

#[tokio::test]
async fn every_bad_description_is_a_422_naming_the_element_as_json_tar_gz_and_zip() {
    let (_, app) = app_with(config(1, 4));
    for (what, urdf, words) in cases() {
        let json = serde_json::to_vec(&serde_json::json!({ "urdf": urdf })).unwrap();
        check_refusal(what, "json", &put(&app, "application/json", json).await, &words);
        check_refusal(what, "tar.gz", &put(&app, "application/gzip", tar_gz(&folder(&urdf))).await, &words);
        check_refusal(what, "zip", &put(&app, "application/zip", zip(&folder(&urdf))).await, &words);
    }
    // Nothing was registered, and the server still serves: a good robot registers.
    let listed = get(&app, "/v1/arms/bad").await;
    assert_eq!(listed.status, StatusCode::NOT_FOUND, "{}", listed.text);
    let good = mesh_scaled("0.5 0.5 0.5");
    let answer = put(&app, "application/gzip", tar_gz(&folder(&good))).await;
    assert_eq!(answer.status, StatusCode::CREATED, "{}", answer.text);
    assert_eq!(answer.body["joint_names"], serde_json::json!(["j1"]));
}

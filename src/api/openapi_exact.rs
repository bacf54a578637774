//! Makes the derived schemas exact where JSON Schema can say what the validators enforce:
//! fixed array lengths, joint vectors of 1 to [`MAX_JOINTS`] values, coordinate and integer
//! bounds, and `oneOf`/`anyOf` for the alternatives (an obstacle's shape, an endpoint's
//! `position` or `joints`, `scenario` or `start` + `goal`). The rules it cannot state are listed
//! in the README ("The document says exactly what is accepted").

use std::f64::consts::TAU;

use serde_json::{Value, json};

use super::arm_store;
use super::http::state;
use super::routes::jobs;
use crate::kinematics::robot::arm::MAX_JOINTS;
use crate::kinematics::robot::builtin::BUILTIN_ARMS;
use crate::kinematics::robot::from_urdf::MAX_CONVEX_PARTS;
use crate::kinematics::robot::tool_shapes::MAX_TOOL_SHAPES;
use crate::limits;
use crate::limits::MAX_LENGTH_MM;
use crate::pipeline::Mode;
use crate::pipeline::validate::{MAX_TOOL_SPEED, MIN_POPULATION, MIN_TOOL_SPEED};
use crate::scenarios;

/// A finite coordinate (mm) within [`limits::MAX_COORDINATE_MM`].
fn coordinate() -> Value {
    json!({ "type": "number", "format": "double",
        "minimum": -limits::MAX_COORDINATE_MM, "maximum": limits::MAX_COORDINATE_MM })
}

/// `[x, y, z]` within the coordinate bound (mm).
fn point() -> Value {
    json!({ "type": "array", "items": coordinate(), "minItems": 3, "maxItems": 3 })
}

/// A component of a unit quaternion or a rotation matrix: within ±1 and the 1e-6 tolerance.
fn unit_component() -> Value {
    json!({ "type": "number", "format": "double", "minimum": -1.000_001, "maximum": 1.000_001 })
}

/// `[x, y, z, w]`; the unit norm is a rule the schema cannot state.
fn quaternion() -> Value {
    let c = unit_component();
    json!({ "type": "array", "items": c, "minItems": 4, "maxItems": 4 })
}

/// A 3 × 3 rotation matrix, rows first; orthonormality is a rule the schema cannot state.
fn rotation() -> Value {
    let c = unit_component();
    let row = json!({ "type": "array", "items": c, "minItems": 3, "maxItems": 3 });
    json!({ "type": "array", "items": row, "minItems": 3, "maxItems": 3 })
}

/// The properties object of component `schema`.
fn props<'a>(doc: &'a mut Value, schema: &str) -> Option<&'a mut serde_json::Map<String, Value>> {
    doc.pointer_mut(&format!("/components/schemas/{schema}/properties")).and_then(Value::as_object_mut)
}

/// Merges `extra` into property `field` of `schema`, keeping its description; a nullable
/// property stays nullable (`type: [array, null]`).
fn refine(doc: &mut Value, schema: &str, field: &str, extra: &Value) {
    let Some(Value::Object(p)) = props(doc, schema).and_then(|p| p.get_mut(field)) else {
        return;
    };
    let nullable = p.get("type").and_then(Value::as_array).is_some_and(|t| t.iter().any(|t| t == "null"));
    if let Value::Object(extra) = extra {
        for (k, v) in extra {
            p.insert(k.clone(), v.clone());
        }
    }
    if nullable && let Some(Value::String(t)) = p.get("type").cloned() {
        p.insert("type".to_owned(), json!([t, "null"]));
    }
}

/// Sets `key: value` on property `field` of `schema`.
fn bound(doc: &mut Value, schema: &str, field: &str, key: &str, value: Value) {
    if let Some(Value::Object(p)) = props(doc, schema).and_then(|p| p.get_mut(field)) {
        p.insert(key.to_owned(), value);
    }
}

/// A joint vector: 1 to `MAX_JOINTS` values (one per joint of the arm is a cross-field rule).
fn joints(items: &Value) -> Value {
    json!({ "type": "array", "items": items, "minItems": 1, "maxItems": MAX_JOINTS })
}

fn finite_number() -> Value {
    json!({ "type": "number", "format": "double" })
}

fn fixed_lengths(doc: &mut Value) {
    for (schema, field) in [
        ("Endpoint", "position"),
        ("PoseInput", "position"),
        ("ShapePose", "position"),
        ("Bounds", "min"),
        ("Bounds", "max"),
        ("WorkspaceRequest", "point"),
        ("Obstacle", "center"),
    ] {
        refine(doc, schema, field, &point());
    }
    for (schema, field) in [
        ("Endpoint", "quaternion"),
        ("PoseInput", "quaternion"),
        ("ShapePose", "quaternion"),
        ("ToolTransform", "quaternion"),
    ] {
        refine(doc, schema, field, &quaternion());
    }
    refine(doc, "PoseInput", "rotation", &rotation());
    let length = json!({ "type": "number", "format": "double", "minimum": -MAX_LENGTH_MM, "maximum": MAX_LENGTH_MM });
    refine(
        doc,
        "ToolTransform",
        "position",
        &json!({ "type": "array", "items": length, "minItems": 3, "maxItems": 3 }),
    );
    let positive_edge = json!({ "type": "number", "format": "double", "exclusiveMinimum": 0,
        "maximum": limits::MAX_COORDINATE_MM });
    refine(doc, "Obstacle", "size", &json!({ "type": "array", "items": positive_edge, "minItems": 3, "maxItems": 3 }));
    refine(doc, "Obstacle", "vertices", &json!({ "type": "array", "items": point() }));
    let index = json!({ "type": "integer", "minimum": 0, "maximum": u64::MAX });
    let triangle = json!({ "type": "array", "items": index, "minItems": 3, "maxItems": 3 });
    refine(doc, "Obstacle", "triangles", &json!({ "type": "array", "items": triangle }));
}

fn joint_vectors(doc: &mut Value) {
    let angle = finite_number;
    for (schema, field) in [("Endpoint", "joints"), ("FkRequest", "joints"), ("IkRequest", "seed")] {
        refine(doc, schema, field, &joints(&angle()));
    }
    if let Some(Value::Object(c)) = props(doc, "CollisionRequest").and_then(|p| p.get_mut("configurations")) {
        c.insert("items".to_owned(), joints(&angle()));
    }
    let rate = json!({ "type": "number", "format": "double", "exclusiveMinimum": 0, "maximum": 1.0e6 });
    for field in ["max_velocity", "max_acceleration", "max_jerk"] {
        refine(doc, "ArmSpec", field, &joints(&rate));
    }
    let radius = json!({ "type": "number", "format": "double", "minimum": 0, "maximum": MAX_LENGTH_MM });
    refine(doc, "ArmSpec", "link_radii", &joints(&radius));
    for field in ["dh", "joint_limits"] {
        bound(doc, "ArmSpec", field, "minItems", json!(1));
        bound(doc, "ArmSpec", field, "maxItems", json!(MAX_JOINTS));
    }
    let length = json!({ "type": "number", "format": "double", "minimum": -MAX_LENGTH_MM, "maximum": MAX_LENGTH_MM });
    let angle = json!({ "type": "number", "format": "double", "minimum": -4.0 * TAU, "maximum": 4.0 * TAU });
    for (field, bounds) in [("a", &length), ("d", &length), ("alpha", &angle), ("theta_offset", &angle)] {
        refine(doc, "DhJoint", field, bounds);
    }
    for field in ["min", "max"] {
        refine(doc, "JointLimit", field, &angle);
    }
    // STL files, base64-encoded, canonical: the bits a padded end drops are zero.
    let base64 = json!({ "type": "string", "contentEncoding": "base64", "pattern": "^([A-Za-z0-9+/]{4})*([A-Za-z0-9+/][AQgw]==|[A-Za-z0-9+/]{2}[AEIMQUYcgkosw048]=)?$" });
    bound(doc, "UrdfArm", "meshes", "additionalProperties", base64);
    refine(doc, "ArmSpec", "joint_names", &joints(&json!({ "type": "string", "minLength": 1 })));
    bound(doc, "ArmSpec", "link_radius", "minimum", json!(0));
    bound(doc, "ArmSpec", "link_radius", "maximum", json!(MAX_LENGTH_MM));
    for field in ["max_velocity", "max_acceleration", "max_jerk"] {
        refine(doc, "JointRateLimits", field, &joints(&rate));
        refine(doc, "UrdfArm", field, &joints(&rate));
    }
}

fn integers(doc: &mut Value) {
    let bench = [
        ("runs", 1, limits::MAX_BENCH_RUNS),
        ("population", MIN_POPULATION, limits::MAX_POPULATION),
        ("iterations", 1, limits::MAX_ITERATIONS),
        ("waypoints", 1, limits::MAX_WAYPOINTS),
    ];
    for (field, min, max) in bench {
        bound(doc, "BenchSpec", field, "minimum", json!(min));
        bound(doc, "BenchSpec", field, "maximum", json!(max));
    }
    bound(doc, "BenchSpec", "deadline_ms", "maximum", json!(state::DEFAULT_MAX_DEADLINE_MS));
    bound(doc, "BenchSpec", "scenarios", "minItems", json!(1));
    bound(doc, "BenchSpec", "scenarios", "uniqueItems", json!(true));
    bound(doc, "BenchSpec", "algorithms", "minItems", json!(1));
    bound(doc, "BenchSpec", "algorithms", "uniqueItems", json!(true));
    bound(doc, "MbmProblem", "index", "maximum", json!(u64::MAX));
    bound(doc, "Endpoint", "branch", "maximum", json!(7));
    bound(doc, "PlanRequest", "max_tool_speed", "minimum", json!(MIN_TOOL_SPEED));
    bound(doc, "PlanRequest", "max_tool_speed", "maximum", json!(MAX_TOOL_SPEED));
    // Query parameters: `offset` is any usize, `limit` 1 to MAX_PAGE.
    if let Some(Value::Array(params)) = doc.pointer_mut("/paths/~1v1~1jobs/get/parameters") {
        for p in params.iter_mut() {
            match p["name"].as_str() {
                Some("offset") => p["schema"]["maximum"] = json!(u64::MAX),
                Some("limit") => p["schema"]["maximum"] = json!(jobs::MAX_PAGE),
                _ => {}
            }
        }
    }
}

/// An obstacle is one of six shapes, each with its own fields (the code refuses the others).
fn obstacle_shapes(doc: &mut Value) {
    let Some(Value::Object(props)) = doc.pointer("/components/schemas/Obstacle/properties").cloned() else {
        return;
    };
    let pick = |shape: Option<&str>, required: &[&str], optional: &[&str]| {
        let mut p = serde_json::Map::new();
        p.insert("id".to_owned(), props.get("id").cloned().unwrap_or(json!({})));
        for f in optional {
            // `null` reads as absent, and an optional field may be absent.
            p.insert((*f).to_owned(), props.get(*f).cloned().unwrap_or(json!({})));
        }
        for f in required {
            let mut s = props.get(*f).cloned().unwrap_or(json!({}));
            // Given means not null: `null` reads as absent, and absent is wrong for a required field.
            if let Some(Value::Array(t)) = s.get("type").cloned() {
                let t: Vec<Value> = t.into_iter().filter(|t| t != "null").collect();
                s["type"] = t.first().cloned().unwrap_or(json!("array"));
            }
            if let Some(Value::Array(one_of)) = s.get("oneOf").cloned() {
                // `{oneOf: [X, {type: null}]}` → X
                if let Some(x) = one_of.into_iter().find(|v| v.get("type") != Some(&json!("null"))) {
                    s = x;
                }
            }
            p.insert((*f).to_owned(), s);
        }
        for f in ["center", "radius", "size", "length", "pose", "vertices", "triangles"] {
            // serde reads `null` as absent, so the other shapes' fields may be `null`.
            p.entry(f.to_owned()).or_insert_with(|| json!({ "type": "null" }));
        }
        let mut required: Vec<&str> = required.to_vec();
        match shape {
            Some(name) => {
                p.insert("shape".to_owned(), json!({ "type": "string", "const": name }));
                required.push("shape");
            }
            None => {
                p.insert("shape".to_owned(), json!({ "type": ["string", "null"], "enum": ["sphere", null] }));
            }
        }
        json!({ "type": "object", "additionalProperties": false, "properties": p, "required": required })
    };
    let variants = vec![
        pick(None, &["center", "radius"], &[]),
        pick(Some("box"), &["size"], &["pose"]),
        pick(Some("cylinder"), &["radius", "length"], &["pose"]),
        pick(Some("capsule"), &["radius", "length"], &["pose"]),
        pick(Some("convex"), &["vertices"], &["pose"]),
        pick(Some("mesh"), &["vertices", "triangles"], &["pose"]),
    ];
    if let Some(Value::Object(o)) = doc.pointer_mut("/components/schemas/Obstacle") {
        o.remove("properties");
        o.remove("type");
        o.remove("additionalProperties");
        o.insert("oneOf".to_owned(), Value::Array(variants));
    }
    let positive = json!({ "exclusiveMinimum": 0, "maximum": limits::MAX_COORDINATE_MM });
    for i in 0..6 {
        for f in ["radius", "length"] {
            let at = format!("/components/schemas/Obstacle/oneOf/{i}/properties/{f}");
            // Only where the shape has the field: the others' stay `null`.
            if let Some(Value::Object(s)) = doc.pointer_mut(&at).filter(|s| s.get("type") != Some(&json!("null"))) {
                s.insert("type".to_owned(), json!("number"));
                s.extend(positive.as_object().cloned().unwrap_or_default());
            }
        }
    }
}

/// A target pose has a `rotation` or a `quaternion`, not both.
fn pose_orientation(doc: &mut Value) {
    let forms = json!([
        { "required": ["rotation"], "properties": { "rotation": { "type": "array" }, "quaternion": { "type": "null" } } },
        { "required": ["quaternion"], "properties": { "quaternion": { "type": "array" }, "rotation": { "type": "null" } } }
    ]);
    if let Some(Value::Object(o)) = doc.pointer_mut("/components/schemas/PoseInput") {
        o.insert("oneOf".to_owned(), forms);
    }
}

/// An endpoint is a position (with an optional quaternion) or a joint vector.
fn endpoint_forms(doc: &mut Value) {
    let forms = json!([
        { "required": ["position"], "properties": { "position": { "type": "array" }, "joints": { "type": "null" } } },
        { "required": ["joints"], "properties": { "joints": { "type": "array" },
            "position": { "type": "null" }, "quaternion": { "type": "null" } } }
    ]);
    if let Some(Value::Object(o)) = doc.pointer_mut("/components/schemas/Endpoint") {
        o.insert("oneOf".to_owned(), forms);
    }
}

/// A plan names a `scenario`, or gives `start` with `goal` or with `segments` (explicit fields
/// override the scenario's).
fn plan_alternatives(doc: &mut Value) {
    let alternatives = json!([
        { "required": ["scenario"], "properties": { "scenario": { "type": "string" } } },
        { "required": ["start", "goal"], "properties": {
            "start": { "$ref": "#/components/schemas/Endpoint" }, "goal": { "$ref": "#/components/schemas/Endpoint" } } },
        { "required": ["start", "segments"], "properties": {
            "start": { "$ref": "#/components/schemas/Endpoint" }, "segments": { "type": "array", "minItems": 1 } } }
    ]);
    if let Some(Value::Object(o)) = doc.pointer_mut("/components/schemas/PlanRequest") {
        o.insert("anyOf".to_owned(), alternatives);
    }
}

/// Scenario names are an enumeration: the built-in presets (point-mode ones for benchmarks).
fn scenario_names(doc: &mut Value) {
    let all: Vec<&str> = scenarios::all().iter().map(|s| s.name.as_str()).collect();
    let point: Vec<&str> = scenarios::all().iter().filter(|s| s.mode == Mode::Point).map(|s| s.name.as_str()).collect();
    bound(
        doc,
        "PlanRequest",
        "scenario",
        "enum",
        json!(all.iter().map(|n| json!(n)).chain([Value::Null]).collect::<Vec<_>>()),
    );
    if let Some(Value::Object(p)) = props(doc, "BenchSpec").and_then(|p| p.get_mut("scenarios")) {
        p.insert("items".to_owned(), json!({ "type": "string", "enum": point }));
    }
}

/// A registered arm is a D-H arm or a URDF robot, not a name.
fn registered_arm_body(doc: &mut Value) {
    let body = json!({ "oneOf": [
        { "$ref": "#/components/schemas/UrdfArm" }, { "$ref": "#/components/schemas/ArmSpec" } ] });
    if let Some(schema) = doc.pointer_mut("/paths/~1v1~1arms~1{name}/put/requestBody/content/application~1json/schema")
    {
        *schema = body;
    }
}

/// A registered arm's name: `[a-z0-9][a-z0-9_-]{0,63}` (lower case, no dots), not a built-in one.
fn arm_names(doc: &mut Value) {
    let mut reserved: Vec<&str> = BUILTIN_ARMS.to_vec();
    reserved.push("default");
    let name = json!({ "type": "string", "pattern": "^[a-z0-9][a-z0-9_-]*$", "minLength": 1,
        "maxLength": arm_store::MAX_ARM_NAME, "not": { "enum": reserved } });
    for method in ["put", "delete"] {
        if let Some(Value::Array(params)) = doc.pointer_mut(&format!("/paths/~1v1~1arms~1{{name}}/{method}/parameters"))
        {
            for p in params.iter_mut().filter(|p| p["name"] == "name") {
                p["schema"] = name.clone();
            }
        }
    }
}

/// An archive's `convex_parts`: 1 (the hulls) to [`MAX_CONVEX_PARTS`] pieces per mesh.
fn convex_parts(doc: &mut Value) {
    if let Some(Value::Array(params)) = doc.pointer_mut("/paths/~1v1~1arms~1{name}/put/parameters") {
        for p in params.iter_mut().filter(|p| p["name"] == "convex_parts") {
            p["schema"] = json!({ "type": "integer", "minimum": 1, "maximum": MAX_CONVEX_PARTS });
        }
    }
}

/// A D-H arm's tool geometry is a sphere, box, cylinder or capsule (the first four obstacle
/// forms), at most [`MAX_TOOL_SHAPES`] of each kind of list.
fn tool_shapes(doc: &mut Value) {
    let Some(Value::Array(forms)) = doc.pointer("/components/schemas/Obstacle/oneOf").cloned() else { return };
    let solid = json!({ "oneOf": forms.into_iter().take(4).collect::<Vec<_>>(),
        "description": "A sphere, box, cylinder or capsule of a tool (mm, posed in its frame)." });
    if let Some(Value::Object(schemas)) = doc.pointer_mut("/components/schemas") {
        schemas.insert("ToolShape".to_owned(), solid);
    }
    for field in ["tool_shapes", "payload_shapes"] {
        if let Some(Value::Object(p)) = props(doc, "ArmSpec").and_then(|p| p.get_mut(field)) {
            p.insert("items".to_owned(), json!({ "$ref": "#/components/schemas/ToolShape" }));
            p.insert("maxItems".to_owned(), json!(MAX_TOOL_SHAPES));
        }
    }
}

/// Applies every refinement to the derived document.
pub fn make_exact(doc: &mut Value) {
    fixed_lengths(doc);
    joint_vectors(doc);
    integers(doc);
    obstacle_shapes(doc);
    tool_shapes(doc);
    endpoint_forms(doc);
    plan_alternatives(doc);
    arm_names(doc);
    convex_parts(doc);
    scenario_names(doc);
    registered_arm_body(doc);
    pose_orientation(doc);
}

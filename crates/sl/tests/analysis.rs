//! Shadermap channel layouts derived from the static phase match what the dynamic phase reads
//! (the paper's rings: `float dist; color Ci`, 4 floats per texel).

use std::path::Path;

use sl::ir::analysis::{
    check_compatible, differences_grid, shadermap_layout, shadermap_lookups, Channel, LayoutError,
    MapName,
};
use sl::ir::Ty;

fn shader(name: &str) -> sl::CompiledShader {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    sl::compile(sl::Input::Path(&dir.join(name)), &[]).unwrap()
}

#[test]
fn rings_layout_is_dist_then_color() {
    let writes = shadermap_layout(&shader("rings_static.sl").ir).unwrap();
    assert_eq!(writes.len(), 1);
    assert_eq!(writes[0].map, MapName::Param("shadermap_name".into()));
    assert_eq!(
        writes[0].channels,
        vec![
            Channel {
                index: 0,
                ty: Ty::Float
            },
            Channel {
                index: 1,
                ty: Ty::Color
            }
        ]
    );
    assert_eq!(writes[0].floats(), 4);
    let reads = shadermap_lookups(&shader("rings_dynamic.sl").ir).unwrap();
    assert_eq!(reads.len(), 1);
    check_compatible(&writes[0], &reads[0]).unwrap();
    assert!(shadermap_layout(&shader("plastic.sl").ir)
        .unwrap()
        .is_empty());
}

/// A shader compiled from source text.
fn c(src: &str) -> sl::CompiledShader {
    sl::compile(
        sl::Input::Source {
            name: "t.sl",
            text: src,
        },
        &[],
    )
    .unwrap()
}

#[test]
fn layout_errors() {
    let conflict =
        c("shadermap_shader s() { shadermap_store(\"m\", 0, 1); shadermap_store(\"m\", 0, Ci); }");
    assert!(matches!(
        shadermap_layout(&conflict.ir),
        Err(LayoutError::Conflict { index: 0, .. })
    ));
    let dynamic = c("shadermap_shader s() { shadermap_store(\"m\", u, 1); }");
    assert!(matches!(
        shadermap_layout(&dynamic.ir),
        Err(LayoutError::DynamicChannel { .. })
    ));
    let writes =
        shadermap_layout(&c("shadermap_shader s() { shadermap_store(\"m\", 0, 1); }").ir).unwrap();
    let reads = shadermap_lookups(
        &c("surface d() { Ci = color shadermap(\"m\", 0) + shadermap(\"m\", 2); }").ir,
    )
    .unwrap();
    assert_eq!(reads[0].map, MapName::Literal("m".into()));
    assert!(matches!(
        check_compatible(&writes[0], &reads[0]),
        Err(LayoutError::Conflict { .. } | LayoutError::Missing { .. })
    ));
}

#[test]
fn grid_differencing_is_found_in_static_phases() {
    let pointwise = c("shadermap_shader s() { shadermap_store(\"m\", 0, noise(P)); }");
    assert!(!differences_grid(&pointwise.ir));
    for call in [
        "Du(u)",
        "area(P)",
        "filterwidth(u)",
        "texture(\"t.png\", s, t)",
    ] {
        let src = format!("shadermap_shader s() {{ shadermap_store(\"m\", 0, {call}); }}");
        assert!(differences_grid(&c(&src).ir), "{call}");
    }
    // The built-in oakplank band-limits itself with the analytic texel footprint: pointwise;
    // paintedplastic reads its texture along Du/Dv axes.
    assert!(!differences_grid(&shader("oakplank_static.sl").ir));
    assert!(differences_grid(&shader("paintedplastic.sl").ir));
}

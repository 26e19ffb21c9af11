//! The runtime knows the hardware only through `sdu-hal`'s `VehicleIo` (ros2_control: the
//! manager knows only the interface): no protocol crate among its dependencies, so a new
//! link (another fieldbus, a simulator) plugs in without touching it.

#[test]
fn the_runtime_depends_on_no_protocol_crate() {
    let manifest = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml"))
        .expect("the runtime's manifest");
    let deps = manifest
        .split("[dependencies]")
        .nth(1)
        .and_then(|rest| rest.split("\n[").next())
        .expect("a [dependencies] table");
    for name in ["sdu-io", "tokio-modbus", "tokio"] {
        assert!(
            !deps
                .lines()
                .any(|l| l.trim_start().starts_with(&format!("{name} "))
                    || l.trim_start().starts_with(&format!("{name}."))
                    || l.trim_start().starts_with(&format!("{name}="))),
            "sdu-runtime depends on {name}:\n{deps}"
        );
    }
    assert!(deps.contains("sdu-hal"), "{deps}");
}

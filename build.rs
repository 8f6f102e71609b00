//! Links the `quatlab` binary as a position-dependent executable on Linux with the GNU
//! toolchain.
//!
//! A position-independent executable is relocated by the dynamic loader at every start: about
//! 10,500 relative relocations (vtables, string and jump tables in `.data.rel.ro`), a third of
//! the instructions of `quatlab --version`, and the pages they write. A short `quatlab check`
//! is mostly start-up, so the binary is linked at a fixed address instead (`-no-pie`, which
//! GCC and Clang accept on Linux). The library, the tests and the benches are compiled as
//! before; only the final link of the binaries changes, and nothing is linked statically.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let env = std::env::var("CARGO_CFG_TARGET_ENV").unwrap_or_default();
    if os == "linux" && env == "gnu" {
        println!("cargo:rustc-link-arg-bins=-no-pie");
    }
}

//! A real editor as the client: Debian's Neovim, headless, starts `quatlab lsp`, opens a
//! file and writes out the diagnostics it received (`tests/nvim/diagnostics.lua`); and the
//! configuration README shows, alone, attaches the server (`tests/nvim/configured.lua`).
//! Without `nvim` the tests are skipped, with a message, except on CI (where `.ci/run`
//! installs it).

use std::process::Command;

#[test]
fn neovim_shows_the_servers_diagnostics() {
    if Command::new("nvim").arg("--version").output().is_err() {
        assert!(
            std::env::var_os("CI").is_none(),
            "nvim is not installed, and CI must run this test (.ci/run installs neovim)"
        );
        eprintln!("skipped: nvim is not installed (apt-get install neovim)");
        return;
    }
    let dir = std::env::temp_dir().join(format!("quatlab-nvim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("lecture.proof");
    std::fs::write(
        &file,
        "angle θ\nquaternion p, q\nclaim cos²θ + sin²θ = 1\nclaim θ p q = θ q p\nclaim cos(2θ) = 2 cos²θ - 1\n",
    )
    .unwrap();
    let out = dir.join("out.txt");
    let status = Command::new("nvim")
        .args([
            "--headless",
            "--clean",
            "-c",
            "luafile tests/nvim/diagnostics.lua",
        ])
        .env("QUATLAB", env!("CARGO_BIN_EXE_quatlab"))
        .env("QUATLAB_FILE", &file)
        .env("QUATLAB_OUT", &out)
        .status()
        .expect("run nvim");
    let printed = std::fs::read_to_string(&out).unwrap_or_default();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(status.success(), "nvim failed: {status:?}\n{printed}");
    let lines: Vec<&str> = printed.lines().collect();
    // One diagnostic, the false step on line 4, an error at the column of its relation's left
    // side (`θ p q` after `claim `: column 7, though `θ` is two bytes), with its witness.
    let diags: Vec<&&str> = lines.iter().filter(|l| !l.starts_with("HOVER")).collect();
    assert_eq!(diags.len(), 1, "{printed}");
    assert!(
        diags[0].starts_with("4:7 ERROR refuted refuted: "),
        "{printed}"
    );
    assert!(diags[0].contains("witness: "), "{printed}");
    assert!(diags[0].contains("hint: "), "{printed}");
    // The hover there: the value of `θ`, an angle.
    let hover = lines
        .iter()
        .find(|l| l.starts_with("HOVER"))
        .expect("a hover");
    assert!(hover.contains("**angle** `θ`"), "{printed}");
}

/// The Neovim 0.7 configuration README shows is `docs/screenshots/init.lua`, the one the
/// screenshot was taken with; and with it alone Neovim attaches `quatlab lsp` to a `.proof`
/// file and shows the refuted step of `docs/screenshots/rotation.proof`, with its witness.
#[test]
fn the_readmes_neovim_configuration_attaches_the_server() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = std::fs::read_to_string(root.join("docs/screenshots/init.lua")).unwrap();
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    assert!(
        readme.contains(&format!("```lua\n{config}```\n")),
        "README.md's Neovim 0.7 snippet is not docs/screenshots/init.lua"
    );
    if Command::new("nvim").arg("--version").output().is_err() {
        assert!(
            std::env::var_os("CI").is_none(),
            "nvim is not installed, and CI must run this test (.ci/run installs neovim)"
        );
        eprintln!("skipped: nvim is not installed (apt-get install neovim)");
        return;
    }
    let dir = std::env::temp_dir().join(format!("quatlab-nvim-config-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out.txt");
    // `quatlab` on the PATH, as the configuration expects.
    let exe = std::path::Path::new(env!("CARGO_BIN_EXE_quatlab"));
    let path = std::env::join_paths(std::iter::once(exe.parent().unwrap().to_path_buf()).chain(
        std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default()),
    ))
    .unwrap();
    let status = Command::new("nvim")
        .arg("--headless")
        .arg("-u")
        .arg(root.join("docs/screenshots/init.lua"))
        .arg("-c")
        .arg(format!(
            "luafile {}",
            root.join("tests/nvim/configured.lua").display()
        ))
        .arg(root.join("docs/screenshots/rotation.proof"))
        .env("PATH", path)
        .env("QUATLAB_OUT", &out)
        .status()
        .expect("run nvim");
    let printed = std::fs::read_to_string(&out).unwrap_or_default();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(status.success(), "nvim failed: {status:?}\n{printed}");
    let lines: Vec<&str> = printed.lines().collect();
    assert!(lines.contains(&"CLIENT quatlab"), "{printed}");
    let diags: Vec<&&str> = lines.iter().filter(|l| !l.starts_with("CLIENT")).collect();
    assert_eq!(diags.len(), 1, "{printed}");
    // The forgotten half angle on line 15, `q = …` after `claim `.
    assert!(
        diags[0].starts_with("15:7 ERROR refuted: the two sides differ"),
        "{printed}"
    );
    assert!(
        diags[0].contains("witness: θ = ") && diags[0].contains("hint: the forgotten half angle"),
        "{printed}"
    );
}

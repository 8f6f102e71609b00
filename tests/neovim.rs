//! A real editor as the client: Debian's Neovim, headless, starts `quatlab lsp`, opens a
//! file and writes out the diagnostics it received (`tests/nvim/diagnostics.lua`). Without
//! `nvim` the test is skipped, with a message, except on CI (where `.ci/run` installs it).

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

//! Rejected vehicle files through the binary: exit status 2, one sentence on
//! stderr naming the file, the TOML path and the line, and no output file.

use crate::common::{scratch, vperf};

/// The generic car with `old` replaced by `new` (which must occur once).
fn edited(old: &str, new: &str) -> String {
    let text = vperf::examples::find("generic-car").unwrap().text;
    assert_eq!(text.matches(old).count(), 1, "`{old}` must occur once");
    text.replace(old, new)
}

#[test]
fn each_rejection_names_file_field_and_line_and_writes_nothing() {
    let cases: &[(&str, &str, &str)] = &[
        ("mass = \"1400 kg\"", "mass = \"-1400 kg\"", "body.mass"),
        ("wheelbase = \"2.60 m\"", "wheelbase = 0", "body.wheelbase"),
        (
            "cg_height = \"0.55 m\"",
            "cg_height = \"0.55 parsecs\"",
            "body.cg_height",
        ),
        (
            "frontal_area = \"2.8 m^2\"",
            "frontal_area = \"2.8 kg\"",
            "body.frontal_area",
        ),
        (
            "front_weight = 0.55",
            "front_weight = 1.3",
            "body.front_weight",
        ),
        (
            "efficiency = 0.90",
            "efficiency = 1.2",
            "transmission.efficiency",
        ),
        (
            "gear_ratios = [3.30, 1.99, 1.36, 1.00, 0.79]",
            "gear_ratios = [3.30, 1.36, 1.99, 1.00, 0.79]",
            "transmission.gear_ratios",
        ),
        (
            "final_drive = 3.85",
            "final_drive = nan",
            "transmission.final_drive",
        ),
        (
            "drive = \"rwd\"",
            "drive = \"sideways\"",
            "transmission.drive",
        ),
        ("[3500, 160]", "[1500, 160]", "engine.torque_curve"),
        ("[5000, 150]", "[5000, -150]", "engine.torque_curve"),
        (
            "rolling_resistance = 0.012",
            "rolling_resistanse = 0.012",
            "rolling_resistanse",
        ),
        ("size = \"195/65R15\"", "size = \"195/65X15\"", "tyres.size"),
    ];
    let dir = scratch("bad-input");
    for (i, (old, new, field)) in cases.iter().enumerate() {
        let file = dir.join(format!("bad{i}.toml"));
        std::fs::write(&file, edited(old, new)).unwrap();
        let out = dir.join(format!("bad{i}.csv"));
        let line = edited(old, new)
            .lines()
            .position(|l| l.contains(new.lines().next().unwrap()))
            .unwrap()
            + 1;
        let r = vperf(&[
            "topspeed",
            file.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(r.status, 2, "{new}: {}", r.stderr);
        assert_eq!(
            r.stderr.lines().count(),
            1,
            "{new}: not one line: {}",
            r.stderr
        );
        assert!(
            r.stderr.contains(&format!("bad{i}.toml:{line}:")),
            "{new}: no file:line {line}: {}",
            r.stderr
        );
        assert!(
            r.stderr.contains(field),
            "{new}: field {field} not named: {}",
            r.stderr
        );
        assert!(!out.exists(), "{new}: output file written");
        assert!(r.stdout.is_empty());
    }
}

#[test]
fn not_toml_not_utf8_and_stdin() {
    let dir = scratch("bad-format");
    let f = dir.join("broken.toml");
    std::fs::write(&f, "name = \"x\"\n[body\nmass = 1\n").unwrap();
    let r = vperf(&["traction", f.to_str().unwrap()]);
    assert_eq!(r.status, 2, "{}", r.stderr);
    assert!(r.stderr.contains("broken.toml:2"), "{}", r.stderr);
    let g = dir.join("latin1.toml");
    std::fs::write(&g, b"name = \"Citro\xebn\"\n").unwrap();
    let r = vperf(&["grade", g.to_str().unwrap()]);
    assert_eq!(r.status, 2, "{}", r.stderr);
    assert!(r.stderr.contains("UTF-8"), "{}", r.stderr);
}

#[test]
fn set_overrides_are_validated_like_the_file() {
    let r = vperf(&["topspeed", "generic-car", "--set", "body.mass=-5"]);
    assert_eq!(r.status, 2);
    assert!(r.stderr.contains("--set body.mass"), "{}", r.stderr);
    let r = vperf(&["topspeed", "generic-car", "--set", "body.masss=1500"]);
    assert_eq!(r.status, 2, "{}", r.stderr);
    // A valid override changes the answer: a longer final drive lowers first gear's top speed.
    let base = vperf(&["topspeed", "generic-car"]);
    let short = vperf(&[
        "topspeed",
        "generic-car",
        "--set",
        "transmission.final_drive=4.4",
    ]);
    assert_eq!(short.status, 0, "{}", short.stderr);
    assert_ne!(base.stdout, short.stdout);
}

#[test]
fn an_output_that_is_an_input_of_the_run_is_refused_and_the_input_kept() {
    let dir = scratch("output-is-input");
    let curve = dir.join("curve.csv");
    std::fs::write(
        &curve,
        "rpm,torque\n1000,110\n2000,140\n3500,160\n5000,150\n6000,132\n",
    )
    .unwrap();
    let text = edited(
        "torque_curve = [[1000, 110], [2000, 140], [3500, 160], [5000, 150], [6000, 132]]",
        "torque_curve = \"curve.csv\"",
    );
    let car = dir.join("car.toml");
    std::fs::write(&car, &text).unwrap();
    let link = dir.join("link.csv");
    #[cfg(unix)]
    std::os::unix::fs::symlink(&car, &link).unwrap();
    let car_s = car.to_str().unwrap();
    let mut targets = vec![car.clone(), curve.clone()];
    if cfg!(unix) {
        targets.push(link.clone());
    }
    for target in &targets {
        let r = vperf(&["traction", car_s, "-o", target.to_str().unwrap()]);
        assert_eq!(r.status, 2, "{target:?}: {}", r.stderr);
        assert!(r.stderr.contains("is an input of this run"), "{}", r.stderr);
        assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    }
    assert_eq!(std::fs::read_to_string(&car).unwrap(), text);
    assert!(std::fs::read_to_string(&curve)
        .unwrap()
        .starts_with("rpm,torque\n1000,110"));
    // The fit's data file likewise; another name in the folder is fine.
    let data = dir.join("points.csv");
    std::fs::write(
        &data,
        "slip,mu\n0,0\n0.05,0.6\n0.1,0.9\n0.2,1.0\n0.5,0.9\n1,0.8\n",
    )
    .unwrap();
    let d = data.to_str().unwrap();
    let r = vperf(&["tyre", "--fit", d, "-o", d]);
    assert_eq!(r.status, 2, "{}", r.stderr);
    let out = dir.join("out.csv");
    let r = vperf(&["traction", car_s, "-o", out.to_str().unwrap()]);
    assert_eq!(r.status, 0, "{}", r.stderr);
    // Only the inputs, the link and the one output are there.
    let names = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(names, 4 + usize::from(cfg!(unix)), "a file left behind");
}

#[cfg(target_os = "linux")]
#[test]
fn a_device_that_refuses_the_table_leaves_no_plot_behind() {
    // /dev/full takes no bytes: the run fails, and the PNG staged beside
    // it is not renamed into place either.
    let dir = scratch("dev-full");
    let png = dir.join("p.png");
    let r = vperf(&[
        "traction",
        "generic-car",
        "--plot",
        png.to_str().unwrap(),
        "-o",
        "/dev/full",
    ]);
    assert_eq!(r.status, 1, "{}", r.stderr);
    assert!(r.stderr.contains("/dev/full"), "{}", r.stderr);
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "a file left behind"
    );
}

#[test]
fn inputs_larger_than_the_limit_are_refused_without_being_read_whole() {
    let dir = scratch("too-large");
    // 5 MB of spaces: valid TOML-ish text, but over the 4 MiB limit.
    let big = dir.join("big.toml");
    std::fs::write(&big, vec![b' '; 5_000_000]).unwrap();
    let r = vperf(&["check", big.to_str().unwrap()]);
    assert_eq!(r.status, 2, "{}", r.stderr);
    assert!(r.stderr.contains("larger than 4 MiB"), "{}", r.stderr);
    let r = crate::common::vperf_with_stdin(&["check", "-"], &vec![0u8; 5_000_000]);
    assert_eq!(r.status, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains("standard input: larger than 4 MiB"),
        "{}",
        r.stderr
    );
    #[cfg(target_os = "linux")]
    {
        let r = vperf(&["check", "/dev/zero"]);
        assert_eq!(r.status, 2, "{}", r.stderr);
        let big_curve = dir.join("car.toml");
        std::fs::write(
            &big_curve,
            edited(
                "torque_curve = [[1000, 110], [2000, 140], [3500, 160], [5000, 150], [6000, 132]]",
                "torque_curve = \"/dev/zero\"",
            ),
        )
        .unwrap();
        let r = vperf(&["check", big_curve.to_str().unwrap()]);
        assert_eq!(r.status, 2, "{}", r.stderr);
        assert!(
            r.stderr.contains("torque curve /dev/zero: larger than"),
            "{}",
            r.stderr
        );
    }
}

#[test]
fn text_that_is_not_utf8_is_an_invalid_input_from_a_file_or_standard_input() {
    let text = vperf::examples::find("generic-car").unwrap().text;
    let mut bytes = text.as_bytes().to_vec();
    bytes.extend_from_slice(b"\n# \xff\n");
    let r = crate::common::vperf_with_stdin(&["check", "-"], &bytes);
    assert_eq!(r.status, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains("<stdin>:") && r.stderr.contains("not UTF-8"),
        "{}",
        r.stderr
    );
    let dir = scratch("not-utf8-fit");
    let data = dir.join("fit.csv");
    std::fs::write(&data, b"slip,mu\n0,0\n0.1,\xff\n").unwrap();
    let r = vperf(&["tyre", "--fit", data.to_str().unwrap()]);
    assert_eq!(r.status, 2, "{}", r.stderr);
    assert!(r.stderr.contains("not UTF-8"), "{}", r.stderr);
}

#[test]
fn a_users_text_is_quoted_on_one_line_and_at_most_60_characters() {
    let long = "a".repeat(300);
    for args in [
        vec![
            "check".to_string(),
            "generic-car".into(),
            "--set".into(),
            format!("body.mass={long}"),
        ],
        vec!["check".to_string(), long.clone()],
        vec![
            "check".to_string(),
            "generic-car".into(),
            "--set".into(),
            "body.mass=1\n2".into(),
        ],
        vec!["check".to_string(), "no\nsuch\nfile".into()],
    ] {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let r = vperf(&a);
        assert_eq!(r.status, 2, "{args:?}: {}", r.stderr);
        assert_eq!(r.stderr.lines().count(), 1, "{args:?}: {}", r.stderr);
        assert!(!r.stderr.contains(&"a".repeat(61)), "{}", r.stderr);
    }
}

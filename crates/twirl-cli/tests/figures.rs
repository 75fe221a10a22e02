//! The paper's figures end to end: `twirl statics --figure 2-2|2-3` and
//! `twirl errors --figure 4-2|4-3` write a CSV and an SVG; the CSV's numbers
//! are checked against closed forms worked by hand below, from the
//! equilibrium equations (Figures 2-2, 2-3) and from tau = J^T F written out
//! joint by joint for the thumb (Figures 4-2, 4-3).

mod support;

use std::path::{Path, PathBuf};

use support::{refused, twirl};

/// A fresh, empty scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    support::scratch("figures-cli", name)
}

/// Runs twirl with `--out-dir dir` appended, asserting success; returns stdout.
fn draw(dir: &Path, args: &[&str]) -> String {
    let mut all = args.to_vec();
    all.extend(["--out-dir", dir.to_str().unwrap()]);
    let out = twirl(&all);
    assert!(out.status.success(), "{out:?}");
    String::from_utf8(out.stdout).unwrap()
}

struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Csv {
    fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text
            .lines()
            .map(|l| l.split(',').map(String::from).collect::<Vec<_>>());
        let header = lines.next().unwrap();
        let rows: Vec<Vec<String>> = lines.collect();
        assert!(rows.iter().all(|r| r.len() == header.len()));
        Self { header, rows }
    }
    fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header))
    }
    fn num(&self, row: &[String], name: &str) -> f64 {
        let field = &row[self.col(name)];
        field
            .parse()
            .unwrap_or_else(|_| panic!("{name} = {field:?}"))
    }
    fn text<'a>(&self, row: &'a [String], name: &str) -> &'a str {
        &row[self.col(name)]
    }
}

fn header_is(csv: &Csv, expected: &str) {
    assert_eq!(csv.header.join(","), expected);
}

fn close(a: f64, b: f64, tolerance: f64, what: &str) {
    assert!((a - b).abs() <= tolerance, "{what}: {a} vs {b}");
}

/// The SVG was written and is labelled.
fn svg_has(path: &Path, texts: &[&str]) {
    let svg = std::fs::read_to_string(path).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(80)]);
    for t in texts {
        assert!(svg.contains(t), "{} lacks {t:?}", path.display());
    }
}

/// The number after `key` in `text` ("beta = 9.85 deg" -> 9.85).
fn number_after(text: &str, key: &str) -> f64 {
    let at = text
        .find(key)
        .unwrap_or_else(|| panic!("{key:?} in {text}"))
        + key.len();
    let digits: String = text[at..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.' || *c == '-')
        .collect();
    digits.parse().unwrap()
}

/// Figures 2-2 and 2-3 by hand. Finger 2 at the origin on the bottom face
/// (n = +y, t = -x), fingers 1 and 3 on the top face y = w (n = -y, t =
/// +x); finger 1 at x1 = w tan(beta) (beta = 0 is directly opposite, and in
/// Figure 2-3 finger 1 keeps pushing along the world line that makes beta
/// with the normal). F3 = (t3, -n3) at (x3, w), with n3 = F cos(phi3), t3 =
/// F sin(phi3). With r1 = (sin b, cos b) w / cos b and theta1 = (-cos b,
/// sin b), F1 = -F1r r1^ + F1theta theta1; moment balance about finger 2:
/// |r1| F1theta + (x3 (-n3) - w t3) = 0, so F1theta = M cos(b) / w with M =
/// x3 n3 + w t3. Then F1.n = F1r cos b - F1theta sin b, F1.t = -F1r sin b -
/// F1theta cos b, and F2 = -(F1 + F3) gives F2.n = F1r cos b - F1theta sin b
/// + n3, F2.t = -F1r sin b - F1theta cos b + t3. Force angles atan2(t, n).
struct BarByHand {
    w: f64,
    x3: f64,
    f1r: f64,
    phi3_deg: f64,
}

impl BarByHand {
    /// (alpha1, alpha2) in degrees for F3 magnitude `f3` at rotation `beta_deg`.
    fn angles(&self, f3: f64, beta_deg: f64) -> (f64, f64) {
        let (b, p) = (beta_deg.to_radians(), self.phi3_deg.to_radians());
        let (n3, t3) = (f3 * p.cos(), f3 * p.sin());
        let f1_theta = (self.x3 * n3 + self.w * t3) * b.cos() / self.w;
        let f1n = self.f1r * b.cos() - f1_theta * b.sin();
        let f1t = -self.f1r * b.sin() - f1_theta * b.cos();
        let (f2n, f2t) = (f1n + n3, f1t + t3);
        (f1t.atan2(f1n).to_degrees(), f2t.atan2(f2n).to_degrees())
    }
}

const BAR_HEADER: &str = "force_angle_1_deg,force_angle_2_deg,force_angle_3_deg,friction_angle_deg,state_1,state_2,state_3";

#[test]
fn figure_2_2_defaults_match_the_equilibrium_by_hand() {
    let dir = scratch("2-2-defaults");
    let stdout = draw(&dir, &["statics", "--figure", "2-2"]);
    let csv_path = dir.join("figure-2-2.csv");
    let svg_path = dir.join("figure-2-2.svg");
    assert!(
        stdout.contains(&format!("wrote {}", csv_path.display())),
        "{stdout}"
    );
    assert!(
        stdout.contains(&format!("wrote {}", svg_path.display())),
        "{stdout}"
    );
    let csv = Csv::read(&csv_path);
    header_is(
        &csv,
        &format!("f3_N,f3_normal_N,f3_tangential_N,{BAR_HEADER}"),
    );
    assert_eq!(csv.rows.len(), 201);
    // Defaults: 4 cm bar, finger 3 12 mm from finger 1, F3 at -20 deg, F1r 1 N.
    let bar = BarByHand {
        w: 0.04,
        x3: -0.012,
        f1r: 1.0,
        phi3_deg: -20.0,
    };
    let phi = 0.5f64.atan().to_degrees();
    for (i, row) in csv.rows.iter().enumerate() {
        let f3 = csv.num(row, "f3_N");
        close(f3, 2.0 * i as f64 / 200.0, 1e-6, "F3 spacing");
        let (a1, a2) = bar.angles(f3, 0.0);
        close(csv.num(row, "force_angle_1_deg"), a1, 1e-3, "alpha1");
        close(csv.num(row, "force_angle_2_deg"), a2, 1e-3, "alpha2");
        close(
            csv.num(row, "friction_angle_deg"),
            phi,
            1e-4,
            "friction angle",
        );
        if f3 > 0.0 {
            close(csv.num(row, "force_angle_3_deg"), -20.0, 1e-3, "alpha3");
        }
        let expected = if a1.abs() > phi + 1e-3 {
            "slips"
        } else if a1.abs() < phi - 1e-3 {
            "sticks"
        } else {
            continue;
        };
        assert_eq!(csv.text(row, "state_1"), expected, "F3 = {f3}");
        assert_eq!(csv.text(row, "state_2"), "sticks");
    }
    // Finger 1 reaches its cone where F3 (sin 20 + (12/40) cos 20) = 0.5 F1r.
    let by_hand = 0.5 / (20f64.to_radians().sin() + 0.3 * 20f64.to_radians().cos());
    let printed = number_after(&stdout, "finger 1 leaves its friction cone first, at F3 = ");
    close(printed, by_hand, 1.5e-3, "where finger 1 slips");
    svg_has(
        &svg_path,
        &[
            "applied force at finger 3, F3 (N)",
            "force angle (deg)",
            "friction cone +-26.6 deg",
            "finger 1",
            "finger 2",
        ],
    );
}

/// Another bar: finger 1 off the line through finger 2 (which is Figure
/// 2-3's geometry at beta = atan(x1 / w)), finger 3 on the other side of it,
/// pushing toward it; negative values as separate arguments.
#[test]
fn figure_2_2_with_other_settings() {
    let dir = scratch("2-2-other");
    draw(
        &dir,
        &[
            "statics",
            "--figure",
            "2-2",
            "--width",
            "0.025",
            "--x1",
            "-0.005",
            "--x3",
            "0.02",
            "--f3-angle",
            "35",
            "--f1r",
            "2",
            "--mu",
            "0.3",
            "--f3-range",
            "0.5,3",
            "--samples",
            "11",
        ],
    );
    let csv = Csv::read(&dir.join("figure-2-2.csv"));
    assert_eq!(csv.rows.len(), 11);
    let bar = BarByHand {
        w: 0.025,
        x3: 0.02,
        f1r: 2.0,
        phi3_deg: 35.0,
    };
    for row in &csv.rows {
        let f3 = csv.num(row, "f3_N");
        let (a1, a2) = bar.angles(f3, (-0.005f64 / 0.025).atan().to_degrees());
        close(csv.num(row, "force_angle_1_deg"), a1, 1e-3, "alpha1");
        close(csv.num(row, "force_angle_2_deg"), a2, 1e-3, "alpha2");
        let p = 35f64.to_radians();
        close(csv.num(row, "f3_normal_N"), f3 * p.cos(), 1e-5, "F3.n");
        close(csv.num(row, "f3_tangential_N"), f3 * p.sin(), 1e-5, "F3.t");
    }
    close(csv.num(&csv.rows[0], "f3_N"), 0.5, 1e-6, "first F3");
    close(csv.num(&csv.rows[10], "f3_N"), 3.0, 1e-6, "last F3");
}

#[test]
fn figure_2_3_defaults_match_the_rotation_by_hand() {
    let dir = scratch("2-3-defaults");
    let stdout = draw(&dir, &["statics", "--figure", "2-3"]);
    let csv = Csv::read(&dir.join("figure-2-3.csv"));
    header_is(&csv, &format!("beta_deg,finger1_x_m,slip_m,{BAR_HEADER}"));
    assert_eq!(csv.rows.len(), 181);
    let bar = BarByHand {
        w: 0.04,
        x3: -0.012,
        f1r: 1.0,
        phi3_deg: -20.0,
    };
    for (i, row) in csv.rows.iter().enumerate() {
        let beta = csv.num(row, "beta_deg");
        close(beta, 20.0 * i as f64 / 180.0, 1e-4, "beta spacing");
        let (a1, a2) = bar.angles(1.2, beta);
        close(csv.num(row, "force_angle_1_deg"), a1, 1e-3, "alpha1");
        close(csv.num(row, "force_angle_2_deg"), a2, 1e-3, "alpha2");
        // Eq. 13 with alpha1 = 0: finger 1 slides w tan(beta) along its face.
        let slide = 0.04 * beta.to_radians().tan();
        close(
            csv.num(row, "finger1_x_m"),
            slide,
            1e-6,
            "finger 1's contact",
        );
        close(csv.num(row, "slip_m"), slide, 1e-6, "eq 13");
        close(csv.num(row, "force_angle_3_deg"), -20.0, 1e-3, "alpha3");
    }
    // Finger 1 sticks again where alpha1(beta) = atan(mu): bisect by hand.
    let phi = 0.5f64.atan().to_degrees();
    let (mut lo, mut hi) = (0.0, 20.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if bar.angles(1.2, mid).0 > phi {
            lo = mid
        } else {
            hi = mid
        }
    }
    let printed = number_after(&stdout, "back inside its friction cone at beta = ");
    close(printed, lo, 6e-3, "stopping rotation");
    assert!((5.0..15.0).contains(&lo), "{lo}");
    svg_has(
        &dir.join("figure-2-3.svg"),
        &[
            "rotation of the bar about finger 2, beta (deg)",
            "force angle (deg)",
            "friction cone",
            "finger 1 sticks again",
        ],
    );
}

/// Figures 4-2 and 4-3 by hand, for the default thumb at q = (0, t, -t)
/// pressing F_d = +y. World: joint 1's axis is the distal direction d = -z,
/// joints 2 and 3 turn about +x, the pad faces n = +y, and d x n = +x. The
/// middle link (length m = 0.05) points along c d + s n (c = cos t, s =
/// sin t), joint 3 to the assumed contact is l_f = 0.05 along d, and the
/// actual contact at l, theta_c on radius r is joint 3 + l d + r (cos
/// theta_c n + sin theta_c x). With tau_i = axis_i . ((p - joint_i) x F):
///   joint 3: r cos(th) Fz + l Fy = l_f
///   joint 2: (m s + r cos(th)) Fz + (m c + l) Fy = m c + l_f
///   joint 1: (m s + r cos(th)) Fx - r sin(th) Fy = 0
/// (right-hand sides: the same torques for F_d at the assumed contact).
/// Joint 2 minus joint 3 gives s Fz + c Fy = c, so
///   Fz = cot(t) (1 - Fy),  Fy = (l_f - r cos(th) cot t) / (l - r cos(th) cot t),
///   Fx = r sin(th) Fy / (m s + r cos(th)).
/// At l = l_f: Fy = 1, Fz = 0, the force is F_d bar a sideways part.
fn thumb_force(t_deg: f64, r: f64, l: f64, theta_deg: f64) -> [f64; 3] {
    let (m, lf) = (0.05, 0.05);
    let (s, c) = t_deg.to_radians().sin_cos();
    let (st, ct) = theta_deg.to_radians().sin_cos();
    let cot = c / s;
    let fy = (lf - r * ct * cot) / (l - r * ct * cot);
    [r * st * fy / (m * s + r * ct), fy, cot * (1.0 - fy)]
}

const ERRORS_HEADER: &str = "theta_c_deg,l_f_m,status,force_x_N,force_y_N,force_z_N,magnitude_ratio,along_angle_deg,around_angle_deg,condition";

/// Checks an `ok` row of Figure 4-2/4-3 against [`thumb_force`].
fn check_thumb_row(csv: &Csv, row: &[String], t_deg: f64, r: f64) {
    let l = csv.num(row, "l_f_m");
    let theta = csv.num(row, "theta_c_deg");
    let f = thumb_force(t_deg, r, l, theta);
    let condition = csv.num(row, "condition");
    let scale = 2e-5 * condition * (1.0 + f[1].abs());
    let what = format!("l = {l}, theta_c = {theta}");
    close(
        csv.num(row, "force_x_N"),
        f[0],
        scale,
        &format!("Fx at {what}"),
    );
    close(
        csv.num(row, "force_y_N"),
        f[1],
        scale,
        &format!("Fy at {what}"),
    );
    close(
        csv.num(row, "force_z_N"),
        f[2],
        scale,
        &format!("Fz at {what}"),
    );
    let norm = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
    close(csv.num(row, "magnitude_ratio"), norm, scale, "ratio");
    // u = +y, v = d = -z (toward the fingertip's end), w = v x u = +x.
    let along = (-f[2]).atan2(f[1]).to_degrees();
    let around = f[0].atan2(f[1].hypot(f[2])).to_degrees();
    let angle_tolerance = 1e-2 * condition;
    close(
        csv.num(row, "along_angle_deg"),
        along,
        angle_tolerance,
        &format!("along at {what}"),
    );
    close(
        csv.num(row, "around_angle_deg"),
        around,
        angle_tolerance,
        &format!("around at {what}"),
    );
}

#[test]
fn figure_4_2_defaults_match_the_joint_torques_by_hand() {
    let dir = scratch("4-2-defaults");
    let stdout = draw(&dir, &["errors", "--figure", "4-2"]);
    let csv = Csv::read(&dir.join("figure-4-2.csv"));
    header_is(&csv, ERRORS_HEADER);
    assert_eq!(csv.rows.len(), 121);
    let mut singular = 0;
    for (i, row) in csv.rows.iter().enumerate() {
        let l = csv.num(row, "l_f_m");
        close(l, 0.06 * i as f64 / 120.0, 1e-7, "l spacing");
        assert_eq!(csv.num(row, "theta_c_deg"), 0.0);
        match csv.text(row, "status") {
            "ok" => check_thumb_row(&csv, row, 45.0, 0.005),
            "singular" => {
                // The pad line crosses the line through joints 2 and 3 at
                // l = r cot(t) = 5 mm, where J' is singular.
                assert!((l - 0.005).abs() < 0.0035, "{l}");
                assert!(csv.num(row, "condition") > 30.0);
                assert!(csv.text(row, "force_y_N").is_empty());
                singular += 1;
            }
            other => panic!("status {other}"),
        }
    }
    assert!(singular >= 1);
    // At the assumed contact the force is F_d: Fy = 1, Fz = 0.
    let nominal = &csv.rows[100];
    close(csv.num(nominal, "force_y_N"), 1.0, 1e-5, "Fy at l_f");
    close(csv.num(nominal, "force_z_N"), 0.0, 1e-5, "Fz at l_f");
    assert!(stdout.contains("convergent"), "{stdout}");
    close(
        number_after(&stdout, "singular point at l_f = "),
        5.0,
        0.01,
        "singular point",
    );
    svg_has(
        &dir.join("figure-4-2.svg"),
        &[
            "contact position along the fingertip, l_f (mm)",
            "force tilt along the fingertip (deg)",
            "force tilt round the fingertip (deg)",
            "|F_a| / |F_d|",
            "friction cone",
            "theta_c = 0 deg",
        ],
    );
}

/// Joint 3 bent back past a right angle: the divergent pattern.
#[test]
fn figure_4_2_divergent_posture() {
    let dir = scratch("4-2-divergent");
    let stdout = draw(
        &dir,
        &[
            "errors",
            "--figure",
            "4-2",
            "--posture",
            "0,120,-120",
            "--r-f",
            "0",
            "--l-f-range",
            "0.02,0.06",
            "--samples",
            "9",
        ],
    );
    assert!(stdout.contains("divergent"), "{stdout}");
    let csv = Csv::read(&dir.join("figure-4-2.csv"));
    assert_eq!(csv.rows.len(), 9);
    for row in &csv.rows {
        assert_eq!(csv.text(row, "status"), "ok");
        check_thumb_row(&csv, row, 120.0, 0.0);
        // r = 0: the normal force is F_d l_f / l, and beyond l_f the tilt
        // points toward the tip (away from the assumed contact).
        let l = csv.num(row, "l_f_m");
        close(csv.num(row, "force_y_N"), 0.05 / l, 1e-4, "F_d l_f / l");
        if l > 0.051 {
            assert!(csv.num(row, "along_angle_deg") > 0.0);
        }
    }
}

#[test]
fn figure_4_3_at_the_nominal_length_the_force_is_f_d() {
    let dir = scratch("4-3");
    let stdout = draw(
        &dir,
        &[
            "errors",
            "--figure",
            "4-3",
            "--l-f",
            "0.05,0.03",
            "--samples",
            "24",
        ],
    );
    let csv = Csv::read(&dir.join("figure-4-3.csv"));
    header_is(&csv, ERRORS_HEADER);
    assert_eq!(csv.rows.len(), 48);
    for (i, row) in csv.rows.iter().enumerate() {
        assert_eq!(csv.text(row, "status"), "ok");
        close(
            csv.num(row, "theta_c_deg"),
            -180.0 + 15.0 * (i % 24) as f64,
            1e-3,
            "theta_c spacing",
        );
        check_thumb_row(&csv, row, 45.0, 0.005);
        let l = csv.num(row, "l_f_m");
        if (l - 0.05).abs() < 1e-9 {
            close(csv.num(row, "force_y_N"), 1.0, 1e-5, "Fy at l_f");
            close(csv.num(row, "force_z_N"), 0.0, 1e-5, "Fz at l_f");
        } else {
            // Nearer the base, the same torques push harder.
            assert!(csv.num(row, "magnitude_ratio") > 1.5);
        }
    }
    // theta_c = 0, the pad, at l_f: offset along F_d's own line, so F_a = F_d.
    let pad = &csv.rows[12];
    assert!(csv.num(pad, "theta_c_deg").abs() < 1e-3);
    for (name, expected) in [("force_x_N", 0.0), ("force_y_N", 1.0), ("force_z_N", 0.0)] {
        close(csv.num(pad, name), expected, 1e-5, name);
    }
    assert!(
        stdout.contains("at l_f = 50 mm the force stays within 8.1 deg of F_d"),
        "{stdout}"
    );
    svg_has(
        &dir.join("figure-4-3.svg"),
        &[
            "contact angle round the fingertip from the pad, theta_c (deg)",
            "force tilt along the fingertip (deg)",
            "l_f = 50 mm",
            "l_f = 30 mm",
            "friction cone",
        ],
    );
}

#[test]
fn an_unwritable_out_dir_exits_2_with_one_line() {
    let dir = scratch("unwritable");
    let file = dir.join("a-file");
    std::fs::write(&file, "not a directory").unwrap();
    let under = file.join("sub");
    for out_dir in [file.to_str().unwrap(), under.to_str().unwrap()] {
        refused(
            &["statics", "--figure", "2-2", "--out-dir", out_dir],
            &["--out-dir", out_dir],
        );
        refused(
            &["errors", "--figure", "4-3", "--out-dir", out_dir],
            &["--out-dir", out_dir],
        );
    }
}

#[test]
fn bad_flag_values_exit_2_naming_flag_and_value() {
    let dir = scratch("bad-values");
    let d = dir.to_str().unwrap();
    let s = |extra: &[&'static str]| {
        let mut a = vec!["statics", "--out-dir", d];
        a.extend_from_slice(extra);
        a
    };
    let e = |extra: &[&'static str]| {
        let mut a = vec!["errors", "--out-dir", d];
        a.extend_from_slice(extra);
        a
    };
    refused(&s(&["--figure", "2-2", "--mu=-1"]), &["--mu = -1"]);
    refused(
        &s(&["--figure", "2-2", "--samples", "1"]),
        &["--samples = 1"],
    );
    refused(
        &s(&["--figure", "2-2", "--x3", "0.5"]),
        &["--x3 = 0.5", "on its face"],
    );
    refused(&s(&["--figure", "2-2", "--width", "0"]), &["--width = 0"]);
    refused(&s(&["--figure", "2-2", "--f1r", "0"]), &["--f1r = 0"]);
    refused(
        &s(&["--figure", "2-2", "--f3-angle", "95"]),
        &["--f3-angle = 95"],
    );
    refused(
        &s(&["--figure", "2-2", "--f3-range", "1,1"]),
        &["--f3-range = 1,1"],
    );
    refused(
        &s(&["--figure", "2-2", "--f3", "1"]),
        &["--f3 is a setting of figure 2-3"],
    );
    refused(
        &s(&["--figure", "2-3", "--beta-end", "60"]),
        &["--beta-end = 60", "runs off its face at beta = 45.0 deg"],
    );
    refused(&s(&["--figure", "2-3", "--f3=-1"]), &["--f3 = -1"]);
    refused(
        &e(&["--figure", "4-2", "--r-f=-0.001"]),
        &["--r-f = -0.001"],
    );
    refused(
        &e(&["--figure", "4-2", "--force", "0,0,0"]),
        &["--force = 0,0,0"],
    );
    refused(
        &e(&["--figure", "4-2", "--force", "0,0,1"]),
        &["--force = 0,0,1", "along the fingertip"],
    );
    refused(
        &e(&["--figure", "4-3", "--theta-c", "0"]),
        &["--theta-c is a setting of figure 4-2"],
    );
    refused(
        &e(&["--figure", "4-3", "--l-f", "0.05,inf"]),
        &["--l-f = inf"],
    );
    // Nothing was written by any of them.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
}

#[test]
fn figure_and_grasp_are_exclusive() {
    let grasp = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/grasp.toml");
    let out = twirl(&[
        "statics",
        "--figure",
        "2-2",
        "--grasp",
        grasp.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    // Figure settings need --figure.
    let out = twirl(&["statics", "--grasp", grasp.to_str().unwrap(), "--mu", "0.3"]);
    assert_eq!(out.status.code(), Some(2));
    refused(
        &[
            "statics",
            "--grasp",
            grasp.to_str().unwrap(),
            "--out-dir",
            "x",
        ],
        &["--out-dir is a setting of --figure"],
    );
    let out = twirl(&["statics", "--figure", "2-2", "--json"]);
    assert_eq!(out.status.code(), Some(2));
    // An unknown figure is a usage error too.
    assert_eq!(twirl(&["errors", "--figure", "2-2"]).status.code(), Some(2));
    assert_eq!(
        twirl(&["statics", "--figure", "4-2"]).status.code(),
        Some(2)
    );
}

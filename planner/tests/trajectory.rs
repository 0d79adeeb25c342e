//! Trajectory, sampling, CSV export and the independent checker.

use std::path::{Path, PathBuf};

type TestResult = Result<(), Box<dyn std::error::Error>>;

use trajgen::check::{CheckOptions, ViolationKind, check};
use trajgen::io::csv::{CsvError, SampleTable, format_f64, read_csv, write_atomic, write_csv_file};
use trajgen::limits::{CartesianLimits, JointLimits, Limits};
use trajgen::trajectory::{
    DEFAULT_SAMPLE_RATE, SampleError, Samples, sample, sample_times, task_derivatives,
};
use trajgen::trajectory::{JointState, MotionError, TaskState, Trajectory, task_state};
use trajgen::{Kinematics, LoadOptions, RuntimeRobot, TaskDerivatives};

fn robot(file: &str) -> RuntimeRobot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../robots")
        .join(file);
    match RuntimeRobot::from_file(&path, &LoadOptions::default()) {
        Ok(r) => r,
        Err(e) => panic!("{}: {e}", path.display()),
    }
}

/// q_j(t) = Σ c_jp t^p, a quartic per joint (non-zero jerk and snap): for the derivative test.
struct Poly {
    coeffs: Vec<[f64; 5]>,
    duration: f64,
}

impl Trajectory for Poly {
    type Scratch = ();
    fn scratch(&self) {}
    fn phase_times(&self, out: &mut Vec<f64>) {
        out.extend([0.0, self.duration]);
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn dof(&self) -> usize {
        self.coeffs.len()
    }
    fn joint_state(&self, t: f64, _: &mut (), out: &mut JointState) -> Result<(), MotionError> {
        let t = t.clamp(0.0, self.duration);
        for (j, c) in self.coeffs.iter().enumerate() {
            out.q[j] = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * c[4])));
            out.qd[j] = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * 4.0 * c[4]));
            out.qdd[j] = 2.0 * c[2] + t * (6.0 * c[3] + t * 12.0 * c[4]);
            out.qddd[j] = 6.0 * c[3] + t * 24.0 * c[4];
        }
        Ok(())
    }
}

/// Rest-to-rest motion q = a + b·s(t/T) with the septic smoothstep s (zero velocity,
/// acceleration and jerk at both ends).
struct Smooth {
    start: Vec<f64>,
    delta: Vec<f64>,
    duration: f64,
}

impl Trajectory for Smooth {
    type Scratch = ();
    fn scratch(&self) {}
    fn phase_times(&self, out: &mut Vec<f64>) {
        out.extend([0.0, self.duration]);
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn dof(&self) -> usize {
        self.start.len()
    }
    fn joint_state(&self, t: f64, _: &mut (), out: &mut JointState) -> Result<(), MotionError> {
        let big_t = self.duration;
        let u = (t / big_t).clamp(0.0, 1.0);
        let u = if u.is_nan() { 0.0 } else { u };
        let s = u.powi(4) * (35.0 - 84.0 * u + 70.0 * u * u - 20.0 * u.powi(3));
        let s1 = 140.0 * u.powi(3) * (1.0 - u).powi(3);
        let s2 = 420.0 * u * u * (1.0 - u).powi(2) * (1.0 - 2.0 * u);
        let s3 = 840.0 * u * (1.0 - u) * (5.0 * u * u - 5.0 * u + 1.0);
        for j in 0..self.start.len() {
            out.q[j] = self.start[j] + self.delta[j] * s;
            out.qd[j] = self.delta[j] * s1 / big_t;
            out.qdd[j] = self.delta[j] * s2 / big_t.powi(2);
            out.qddd[j] = self.delta[j] * s3 / big_t.powi(3);
        }
        Ok(())
    }
}

/// A fresh temporary directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> std::io::Result<TempDir> {
        let dir = std::env::temp_dir().join(format!("trajgen-test-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir)?;
        Ok(TempDir(dir))
    }
    fn entries(&self) -> std::io::Result<Vec<String>> {
        let mut v = Vec::new();
        for e in std::fs::read_dir(&self.0)? {
            v.push(e?.file_name().to_string_lossy().into_owned());
        }
        v.sort();
        Ok(v)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn rel_close(a: f64, b: f64, scale: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * scale.max(1.0)
}

fn check_task_derivatives(kin: &RuntimeRobot, traj: &Poly) {
    let n = kin.dof();
    let m = kin.task().dim();
    let mut js = JointState::new(n);
    let mut ts = TaskState::for_robot(kin);
    let mut scratch = TaskDerivatives::for_robot(kin, 3);
    let h = 1e-4;
    let state_at = |t: f64, js: &mut JointState, ts: &mut TaskState, s: &mut TaskDerivatives| {
        if let Err(e) = traj.state(t, js) {
            panic!("{e}");
        }
        task_state(kin, js, s, ts);
        ts.clone()
    };
    for &t in &[0.3, 0.55, 0.8] {
        let c = state_at(t, &mut js, &mut ts, &mut scratch);
        let p = state_at(t + h, &mut js, &mut ts, &mut scratch);
        let mm = state_at(t - h, &mut js, &mut ts, &mut scratch);
        for i in 0..m {
            let fd = |a: &[f64], b: &[f64]| (a[i] - b[i]) / (2.0 * h);
            let (d1, d2, d3) = (fd(&p.x, &mm.x), fd(&p.xd, &mm.xd), fd(&p.xdd, &mm.xdd));
            assert!(
                rel_close(c.xd[i], d1, c.xd[i].abs(), 1e-6),
                "xd[{i}] {} vs fd {d1}",
                c.xd[i]
            );
            assert!(
                rel_close(c.xdd[i], d2, c.xdd[i].abs(), 1e-6),
                "xdd[{i}] {} vs fd {d2}",
                c.xdd[i]
            );
            assert!(
                rel_close(c.xddd[i], d3, c.xddd[i].abs(), 1e-5),
                "xddd[{i}] {} vs fd {d3}",
                c.xddd[i]
            );
        }
    }
}

#[test]
fn task_state_matches_finite_differences() -> TestResult {
    let scorbot = robot("scorbot.toml");
    let traj = Poly {
        coeffs: vec![
            [0.1, 0.8, -0.5, 0.7, -0.3],
            [-0.6, -0.4, 0.9, -0.2, 0.4],
            [0.7, 0.5, -0.8, 0.6, -0.5],
        ],
        duration: 1.0,
    };
    check_task_derivatives(&scorbot, &traj);

    let ur5 = robot("ur5.toml");
    let coeffs = (0..ur5.dof())
        .map(|j| {
            let s = j as f64;
            [
                0.2 * s - 0.5,
                0.3 + 0.1 * s,
                -0.4 + 0.15 * s,
                0.2 - 0.1 * s,
                0.1,
            ]
        })
        .collect();
    check_task_derivatives(
        &ur5,
        &Poly {
            coeffs,
            duration: 1.0,
        },
    );
    Ok(())
}

#[test]
fn joint_state_is_held_outside_the_interval() -> TestResult {
    let traj = Poly {
        coeffs: vec![[0.1, 0.8, -0.5, 0.7, -0.3]],
        duration: 1.0,
    };
    let (mut a, mut b) = (JointState::new(1), JointState::new(1));
    traj.state(-3.0, &mut a)?;
    traj.state(0.0, &mut b)?;
    assert_eq!(a, b);
    traj.state(7.0, &mut a)?;
    traj.state(1.0, &mut b)?;
    assert_eq!(a, b);
    Ok(())
}

#[test]
fn sampling_count_and_exact_last_sample() -> TestResult {
    let t = sample_times(1.0, 2000.0)?;
    assert_eq!(t.len(), 2001);
    assert_eq!(*t.last().ok_or("missing value")?, 1.0);
    assert_eq!(t[1], 1.0 / 2000.0);
    assert_eq!(t[1999], 1999.0 / 2000.0);

    // Not a whole number of periods: the last sample at the duration, closer than a period.
    let d = 1.000_33;
    let t = sample_times(d, 2000.0)?;
    assert_eq!(t.len(), 2002);
    assert_eq!(*t.last().ok_or("missing value")?, d);
    assert_eq!(t[2000], 1.0);
    assert!(d - t[2000] < 1.0 / 2000.0);
    assert!(t.windows(2).all(|w| w[1] > w[0]));

    // A whole number of periods up to rounding: no vanishing last interval.
    let d = 0.1 + 0.2; // 0.30000000000000004
    let t = sample_times(d, 10.0)?;
    assert_eq!(t.len(), 4);
    assert_eq!(t[3], d);

    assert_eq!(sample_times(0.0, 2000.0)?, vec![0.0]);
    for rate in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            sample_times(1.0, rate),
            Err(SampleError::InvalidRate(_))
        ));
    }
    assert!(matches!(
        sample_times(f64::NAN, 1.0),
        Err(SampleError::InvalidDuration(_))
    ));
    assert!(matches!(
        sample_times(-1.0, 1.0),
        Err(SampleError::InvalidDuration(_))
    ));
    assert!(matches!(
        sample_times(1e6, 1e3),
        Err(SampleError::TooManySamples { .. })
    ));
    assert!(matches!(
        sample_times(1e300, 1e300),
        Err(SampleError::TooManySamples { .. })
    ));

    let kin = robot("scorbot.toml");
    let traj = smooth3();
    let s = sample(&traj, &kin, DEFAULT_SAMPLE_RATE)?;
    assert_eq!(s.len(), 1601);
    assert_eq!(s.t(s.len() - 1), traj.duration);
    let mut js = JointState::new(3);
    traj.state(traj.duration, &mut js)?;
    assert_eq!(s.q(s.len() - 1), js.q.as_slice());
    let mut scratch = TaskDerivatives::for_robot(&kin, 0);
    kin.evaluate(&js.q, &mut scratch);
    for (a, b) in s.x(s.len() - 1).iter().zip(scratch.value()) {
        assert!((a - b).abs() <= 1e-15, "{a} vs {b}");
    }

    let wrong = Poly {
        coeffs: vec![[0.0; 5]],
        duration: 1.0,
    };
    assert!(matches!(
        sample(&wrong, &kin, 100.0),
        Err(SampleError::DofMismatch { .. })
    ));
    Ok(())
}

fn smooth3() -> Smooth {
    Smooth {
        start: vec![0.2, -0.9, 1.1],
        delta: vec![0.8, 0.5, -0.6],
        duration: 0.8,
    }
}

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        // xorshift64*
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
}

#[test]
fn numbers_round_trip_bit_for_bit() -> TestResult {
    let mut values = vec![
        0.0,
        -0.0,
        1e-20,
        -1e-20,
        5e-324,
        -5e-324,
        2.2250738585072014e-308,
        2.225073858507201e-308,
        f64::MAX,
        f64::MIN,
        f64::MIN_POSITIVE,
        1e16,
        9_999_999_999_999_998.0,
        1e-5,
        9.999_999_999_999_999e-6,
        0.1,
        1.0 / 3.0,
        123_456.789,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for _ in 0..100_000 {
        let x = f64::from_bits(rng.next());
        if !x.is_nan() {
            values.push(x);
        }
        // Subnormals and ordinary magnitudes too.
        values.push(f64::from_bits(rng.next() >> 12));
        values.push((rng.next() as f64 / u64::MAX as f64 - 0.5) * 10.0);
    }
    let mut s = String::new();
    for &x in &values {
        s.clear();
        format_f64(&mut s, x);
        let back: f64 = s.parse().unwrap_or_else(|e| panic!("{s}: {e}"));
        assert_eq!(back.to_bits(), x.to_bits(), "{x:e} printed as {s}");
        assert!(s.len() <= 24, "{x:e} printed as long {s}");
    }
    s.clear();
    format_f64(&mut s, f64::NAN);
    assert!(s.parse::<f64>()?.is_nan());
    Ok(())
}

fn same_bits(a: &SampleTable, b: &SampleTable) -> bool {
    a.header() == b.header()
        && a.len() == b.len()
        && (0..a.len()).all(|k| {
            a.row(k)
                .iter()
                .zip(b.row(k))
                .all(|(x, y)| x.to_bits() == y.to_bits())
        })
}

#[test]
fn csv_round_trip_is_exact() -> TestResult {
    let dir = TempDir::new("roundtrip")?;
    for (file, traj) in [
        ("scorbot.toml", smooth3()),
        (
            "ur5.toml",
            Smooth {
                start: vec![0.1, -1.2, 1.3, -0.4, 0.5, 0.6],
                delta: vec![0.5, 0.3, -0.4, 0.6, -0.7, 0.2],
                duration: 0.3,
            },
        ),
    ] {
        let kin = robot(file);
        let samples = sample(&traj, &kin, 1000.0)?;
        let path = dir.0.join("traj.csv");
        write_csv_file(&samples, &path)?;
        let table = read_csv(&path)?;
        assert!(same_bits(&table, &SampleTable::from_samples(&samples)));
        assert_eq!(table.dof(), kin.dof());
        assert_eq!(table.task_dim(), kin.task().dim());
        let text = std::fs::read_to_string(&path)?;
        let header = text.lines().next().ok_or("missing value")?;
        if kin.dof() == 3 {
            assert_eq!(
                header,
                "t,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3,qddd1,qddd2,qddd3,x,y,z"
            );
        } else {
            assert!(header.ends_with(",qddd6,x,y,z,roll,pitch,yaw"), "{header}");
        }
        assert_eq!(dir.entries()?, vec!["traj.csv".to_string()]);
    }
    Ok(())
}

#[test]
fn atomic_write_never_leaves_a_partial_file() -> TestResult {
    let dir = TempDir::new("atomic")?;
    let kin = robot("scorbot.toml");
    let samples = sample(&smooth3(), &kin, 100.0)?;

    // Into a directory that does not exist.
    let missing = dir.0.join("no/such/dir/traj.csv");
    match write_csv_file(&samples, &missing) {
        Err(e @ CsvError::Write { .. }) => {
            assert!(e.to_string().contains("no/such/dir/traj.csv"), "{e}")
        }
        other => panic!("expected a write error, got {other:?}"),
    }
    assert!(dir.entries()?.is_empty());

    // An injected failure half way: no temporary file, no target.
    let target = dir.0.join("out.csv");
    let r = write_atomic(&target, |w| {
        w.write_all(b"t,q1\n0,")?;
        Err(std::io::Error::other("injected failure"))
    });
    let e = r.err().ok_or("expected an error")?;
    assert!(
        e.to_string().contains("out.csv") && e.to_string().contains("injected"),
        "{e}"
    );
    assert!(dir.entries()?.is_empty(), "{:?}", dir.entries()?);

    // An existing file is replaced only by a complete new one.
    write_csv_file(&samples, &target)?;
    let before = std::fs::read(&target)?;
    let r = write_atomic(&target, |w| {
        w.write_all(b"garbage")?;
        Err(std::io::Error::other("injected failure"))
    });
    assert!(r.is_err());
    assert_eq!(std::fs::read(&target)?, before);
    assert_eq!(dir.entries()?, vec!["out.csv".to_string()]);

    // A directory as the target: error, nothing left behind.
    let sub = dir.0.join("sub");
    std::fs::create_dir(&sub)?;
    assert!(write_csv_file(&samples, &sub).is_err());
    assert_eq!(
        dir.entries()?,
        vec!["out.csv".to_string(), "sub".to_string()]
    );
    assert!(std::fs::read_dir(&sub)?.next().is_none());
    Ok(())
}

#[test]
fn read_csv_errors_name_file_line_and_column() -> TestResult {
    let dir = TempDir::new("readerr")?;
    let path = dir.0.join("bad.csv");
    let write = |text: &str| std::fs::write(&path, text);

    write("t,q1,qd1,qdd1,qddd1,x\n0,1,2,3,4,5\n0.5,1,2,oops,4,5\n")?;
    let e = read_csv(&path).err().ok_or("expected an error")?;
    assert!(
        matches!(&e, CsvError::Number { line: 3, column: 9, field: 4, name, text, .. } if name == "qdd1" && text == "oops"),
        "{e:?}"
    );
    let msg = e.to_string();
    assert!(msg.contains("bad.csv:3:9") && msg.contains("qdd1"), "{msg}");

    write("t,q1,qd1,qdd1,qddd1\n0,1,2,3\n")?;
    assert!(matches!(
        read_csv(&path),
        Err(CsvError::FieldCount {
            line: 2,
            found: 4,
            expected: 5,
            ..
        })
    ));

    write("t,q1,q2,qd1,qdd1,qddd1\n")?;
    let e = read_csv(&path).err().ok_or("expected an error")?;
    assert!(
        matches!(
            &e,
            CsvError::Header {
                field: 5,
                column: 13,
                ..
            }
        ),
        "{e:?}"
    );

    write("")?;
    assert!(matches!(read_csv(&path), Err(CsvError::Empty { .. })));
    assert!(matches!(
        read_csv(&dir.0.join("missing.csv")),
        Err(CsvError::Read { .. })
    ));
    Ok(())
}

/// Limits a little above the maxima of the samples (joint columns and analytic task derivatives).
///
/// The Cartesian limits get another 0.1 %: the checker's task rates (by Taylor arithmetic
/// through the forward kinematics) and `task_derivatives` (through the tensors) agree to
/// rounding, not bit for bit.
fn limits_above(s: &Samples, kin: &RuntimeRobot, factor: f64) -> Limits {
    let task = task_derivatives(s, kin);
    let colmax =
        |f: &dyn Fn(usize) -> f64| (0..s.len()).map(f).fold(0.0_f64, |a, v| a.max(v.abs()));
    let joint = (0..s.dof())
        .map(|j| JointLimits {
            position: Some([-3.0, 3.0]),
            velocity: Some(factor * colmax(&|k| s.qd(k)[j])),
            acceleration: Some(factor * colmax(&|k| s.qdd(k)[j])),
            jerk: Some(factor * colmax(&|k| s.qddd(k)[j])),
        })
        .collect();
    let axis = |f: &dyn Fn(usize, usize) -> f64| {
        (0..s.task_dim())
            .map(|i| 1.001 * factor * colmax(&|k| f(k, i)))
            .collect::<Vec<f64>>()
    };
    Limits {
        joint,
        cartesian: Some(CartesianLimits {
            velocity: Some(axis(&|k, i| task.xd(k)[i])),
            acceleration: Some(axis(&|k, i| task.xdd(k)[i])),
            jerk: Some(axis(&|k, i| task.xddd(k)[i])),
            norm: false,
        }),
    }
}

fn smooth_table() -> Result<(Samples, SampleTable), Box<dyn std::error::Error>> {
    let kin = robot("scorbot.toml");
    let samples = sample(&smooth3(), &kin, DEFAULT_SAMPLE_RATE)?;
    let table = SampleTable::from_samples(&samples);
    Ok((samples, table))
}

#[test]
fn checker_accepts_a_smooth_trajectory_within_limits() -> TestResult {
    let (samples, table) = smooth_table()?;
    let limits = limits_above(&samples, &robot("scorbot.toml"), 1.0);
    let report = check(
        &table,
        &robot("scorbot.toml"),
        &limits,
        &CheckOptions::default(),
    );
    assert!(report.feasible, "{report}\n{:#?}", report.violations);
    let r = report.max_ratio;
    // Joint ratios come straight from the columns: exactly 1 at the limit.
    assert_eq!(r.joint_velocity, Some(1.0));
    assert_eq!(r.joint_jerk, Some(1.0));
    // The task rates at the samples, against limits 0.1 % above their maxima.
    for v in [
        r.cartesian_velocity,
        r.cartesian_acceleration,
        r.cartesian_jerk,
    ] {
        let v = v.ok_or("missing value")?;
        assert!((v - 1.0 / 1.001).abs() < 1e-12, "{v}");
    }
    assert!(report.to_string().starts_with("feasible"), "{report}");

    // Norm limits on x, y, z.
    let mut norm = limits.clone();
    let c = norm.cartesian.as_mut().ok_or("missing value")?;
    c.norm = true;
    for (v, value) in [
        (&mut c.velocity, 10.0),
        (&mut c.acceleration, 100.0),
        (&mut c.jerk, 1e4),
    ] {
        if let Some(v) = v {
            v[..3].fill(value);
        }
    }
    let report = check(
        &table,
        &robot("scorbot.toml"),
        &norm,
        &CheckOptions::default(),
    );
    assert!(report.feasible, "{report}");
    assert_eq!(report.axes.len(), 1);
    assert_eq!(report.axes[0].name, "|xyz|");

    let json = serde_json::to_value(&report)?;
    let keys: Vec<&str> = json["max_ratio"]
        .as_object()
        .ok_or("max_ratio is not an object")?
        .keys()
        .map(String::as_str)
        .collect();
    for k in [
        "joint_velocity",
        "joint_acceleration",
        "joint_jerk",
        "cartesian_velocity",
        "cartesian_acceleration",
        "cartesian_jerk",
    ] {
        assert!(keys.contains(&k), "{keys:?}");
    }
    assert_eq!(json["feasible"], true);

    // No limits at all: ratios are null.
    let bare = Limits {
        joint: vec![JointLimits::default(); 3],
        cartesian: None,
    };
    let report = check(
        &table,
        &robot("scorbot.toml"),
        &bare,
        &CheckOptions::default(),
    );
    assert!(report.feasible);
    assert!(serde_json::to_value(&report)?["max_ratio"]["joint_velocity"].is_null());
    Ok(())
}

#[test]
fn checker_rejects_a_velocity_one_percent_over() -> TestResult {
    let (samples, table) = smooth_table()?;
    let mut limits = limits_above(&samples, &robot("scorbot.toml"), 1.0);
    let j = 1;
    let col = table.qd_col(j);
    let (k_max, v_max) = (0..table.len())
        .map(|k| (k, table.get(k, col).abs()))
        .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    limits.joint[j].velocity = Some(v_max / 1.01);
    let report = check(
        &table,
        &robot("scorbot.toml"),
        &limits,
        &CheckOptions::default(),
    );
    assert!(!report.feasible);
    let ratio = report.max_ratio.joint_velocity.ok_or("missing value")?;
    assert!((ratio - 1.01).abs() < 1e-12, "{ratio}");
    let w = report
        .worst
        .joint_velocity
        .as_ref()
        .ok_or("missing value")?;
    assert_eq!((w.column.as_str(), w.index), ("qd2", k_max));
    assert_eq!(w.time, table.get(k_max, 0));
    assert_eq!(report.violations.len(), 1, "{:#?}", report.violations);
    let v = report.worst_violation().ok_or("missing value")?;
    assert_eq!((v.kind, v.index), (ViolationKind::Limit, k_max));
    let text = report.to_string();
    assert!(
        text.contains(&format!("sample {k_max}")) && text.contains("qd2"),
        "{text}"
    );
    Ok(())
}

#[test]
fn checker_rejects_a_jump_in_acceleration() -> TestResult {
    let (samples, mut table) = smooth_table()?;
    let limits = limits_above(&samples, &robot("scorbot.toml"), 1.0);
    let col = table.qdd_col(0);
    let k0 = 700;
    let jump = 0.05 * limits.joint[0].acceleration.ok_or("missing value")?;
    for k in k0..table.len() {
        *table.get_mut(k, col) += jump;
    }
    let report = check(
        &table,
        &robot("scorbot.toml"),
        &limits,
        &CheckOptions::default(),
    );
    assert!(!report.feasible);
    let cont = report
        .violations
        .iter()
        .find(|v| v.kind == ViolationKind::Continuity)
        .ok_or_else(|| format!("{:#?}", report.violations))?;
    assert_eq!(
        (cont.column.as_str(), cont.index, cont.count),
        ("qdd1", k0, 1)
    );
    // The jump plus at most the natural change over one period (jmax·dt, the allowed jump).
    assert!((cont.value - jump).abs() <= cont.limit, "{cont:?}");
    Ok(())
}

#[test]
fn checker_rejects_an_inconsistent_velocity_column() -> TestResult {
    let (samples, mut table) = smooth_table()?;
    let limits = limits_above(&samples, &robot("scorbot.toml"), 1.2);
    let col = table.qd_col(2);
    // 1 % too large on every sample (still within the limit): q no longer integrates qd.
    for k in 0..table.len() {
        *table.get_mut(k, col) *= 1.01;
    }
    let report = check(
        &table,
        &robot("scorbot.toml"),
        &limits,
        &CheckOptions::default(),
    );
    assert!(!report.feasible);
    assert!(
        report
            .violations
            .iter()
            .all(|v| v.kind == ViolationKind::Consistency),
        "{:#?}",
        report.violations
    );
    let v = report.worst_violation().ok_or("missing value")?;
    assert_eq!(v.column, "qd3");
    // The worst mismatch is where |qd| peaks (the middle of the motion).
    assert!((v.index as i64 - 800).abs() <= 2, "{v:?}");

    // A single corrupted sample is found too, by both levels that read qd: q against qd
    // (reported on qd1) and qd against qdd and qddd (reported on qdd1).
    let (_, mut table) = smooth_table()?;
    let col = table.qd_col(0);
    *table.get_mut(333, col) *= 1.01;
    let report = check(
        &table,
        &robot("scorbot.toml"),
        &limits,
        &CheckOptions::default(),
    );
    let found: Vec<(ViolationKind, &str, usize, usize)> = report
        .violations
        .iter()
        .map(|v| (v.kind, v.column.as_str(), v.index, v.count))
        .collect();
    assert_eq!(
        found,
        [
            (ViolationKind::Consistency, "qdd1", 333, 1),
            (ViolationKind::Consistency, "qd1", 333, 1)
        ],
        "{:#?}",
        report.violations
    );
    Ok(())
}

#[test]
fn checker_flags_time_nonfinite_and_layout_problems() -> TestResult {
    let (samples, table) = smooth_table()?;
    let limits = limits_above(&samples, &robot("scorbot.toml"), 1.1);
    let mut t = table.clone();
    *t.get_mut(10, 0) = t.get(9, 0);
    let r = check(
        &t,
        &robot("scorbot.toml"),
        &limits,
        &CheckOptions::default(),
    );
    assert_eq!(
        r.worst_violation().ok_or("missing value")?.kind,
        ViolationKind::Time
    );

    let mut t = table.clone();
    *t.get_mut(20, 3) = f64::NAN;
    let r = check(
        &t,
        &robot("scorbot.toml"),
        &limits,
        &CheckOptions::default(),
    );
    assert!(!r.feasible);
    assert_eq!(
        r.worst_violation().ok_or("missing value")?.kind,
        ViolationKind::NonFinite
    );

    let mut few = limits.clone();
    few.joint.pop();
    let r = check(
        &table,
        &robot("scorbot.toml"),
        &few,
        &CheckOptions::default(),
    );
    assert_eq!(
        r.worst_violation().ok_or("missing value")?.kind,
        ViolationKind::Layout
    );

    let mut narrow = limits.clone();
    narrow.joint[0].position = Some([0.0, 0.9]);
    let r = check(
        &table,
        &robot("scorbot.toml"),
        &narrow,
        &CheckOptions::default(),
    );
    let v = r.worst_violation().ok_or("missing value")?;
    assert_eq!(
        (v.kind, v.column.as_str()),
        (ViolationKind::PositionRange, "q1")
    );
    Ok(())
}

/// Piecewise-constant jerk (a PTP-like profile), integrated exactly; phases not aligned with the
/// sample grid, one of them much shorter than a sample period.
struct JerkPhases {
    phases: Vec<(f64, f64)>,
    scale: Vec<f64>,
}

impl Trajectory for JerkPhases {
    type Scratch = ();
    fn scratch(&self) {}
    fn phase_times(&self, out: &mut Vec<f64>) {
        let mut t = 0.0;
        out.push(t);
        for &(d, _) in &self.phases {
            t += d;
            out.push(t);
        }
    }
    fn duration(&self) -> f64 {
        self.phases.iter().map(|p| p.0).sum()
    }
    fn dof(&self) -> usize {
        self.scale.len()
    }
    fn joint_state(&self, t: f64, _: &mut (), out: &mut JointState) -> Result<(), MotionError> {
        let (mut p, mut v, mut a) = (0.0, 0.0, 0.0);
        let mut left = t.max(0.0);
        let mut jerk = 0.0;
        for &(d, j) in &self.phases {
            let h = left.min(d);
            p += h * (v + h * (a / 2.0 + h * j / 6.0));
            v += h * (a + h * j / 2.0);
            a += h * j;
            jerk = if left <= d { j } else { 0.0 };
            left -= h;
            if left <= 0.0 {
                break;
            }
        }
        if left > 0.0 {
            jerk = 0.0;
        }
        for (i, s) in self.scale.iter().enumerate() {
            out.q[i] = s * p;
            out.qd[i] = s * v;
            out.qdd[i] = s * a;
            out.qddd[i] = s * jerk;
        }
        Ok(())
    }
}

#[test]
fn checker_accepts_a_piecewise_constant_jerk_profile_at_its_limits() -> TestResult {
    let j = 10.0;
    let traj = JerkPhases {
        phases: vec![
            (0.12345, j),
            (0.05671, 0.0),
            (0.12345, -j),
            (0.3001, 0.0),
            (0.12345, -j),
            (0.000_013, 0.0),
            (0.05671, 0.0),
            (0.12345, j),
        ],
        scale: vec![1.0, -0.5, 0.25],
    };
    let kin = robot("scorbot.toml");
    let samples = sample(&traj, &kin, DEFAULT_SAMPLE_RATE)?;
    let table = SampleTable::from_samples(&samples);
    let mut limits = limits_above(&samples, &robot("scorbot.toml"), 1.0);
    // The jerk limit is reached exactly on every joint.
    for (l, s) in limits.joint.iter_mut().zip(&traj.scale) {
        l.jerk = Some(j * s.abs());
    }
    let report = check(
        &table,
        &robot("scorbot.toml"),
        &limits,
        &CheckOptions::default(),
    );
    assert!(report.feasible, "{report}\n{:#?}", report.violations);
    assert_eq!(report.max_ratio.joint_jerk, Some(1.0));
    Ok(())
}

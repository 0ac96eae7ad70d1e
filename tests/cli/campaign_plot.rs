//! `ascent sweep --plot` and `ascent montecarlo --plot` end to end: the
//! campaign page parses as XML, has its panels and labels, counts what the
//! CSV holds (the same rows feed both), is the same bytes for the same input
//! at any thread count, draws only a shard's flights, and is refused like
//! `-o`. (Built without the `plot` feature, `--plot` is refused: the last
//! test.)

#[cfg(feature = "plot")]
mod on {
    use crate::{ascent, repo};
    use predicates::prelude::*;
    use std::fs;
    use std::path::Path;

    /// The text of every <text> element of an SVG, trimmed.
    fn texts(svg: &str) -> Vec<String> {
        let doc = roxmltree::Document::parse(svg).expect("the page is well-formed XML");
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        doc.descendants()
            .filter(|n| n.has_tag_name("text"))
            .filter_map(|n| n.text())
            .map(|t| t.trim().to_string())
            .filter(|t| !t.is_empty())
            .collect()
    }

    /// Every campaign page's panel titles.
    const PANELS: [&str; 5] = [
        "Final orbit of each flight",
        "Propellant margin (propellant_left_kg)",
        "Final inclination",
        "Final apoapsis",
        "Final periapsis",
    ];

    fn has(t: &[String], s: &str) -> bool {
        t.iter().any(|x| x == s)
    }

    /// Run `ascent COMMAND ARGS -o dir/NAME.csv --plot dir/NAME.svg`: (csv, svg).
    fn run(dir: &Path, name: &str, command: &str, args: &[&str]) -> (String, String) {
        let (csv, svg) = (dir.join(format!("{name}.csv")), dir.join(format!("{name}.svg")));
        ascent().arg(command).args(args).arg("-o").arg(&csv).arg("--plot").arg(&svg).assert().success();
        (fs::read_to_string(csv).unwrap(), fs::read_to_string(svg).unwrap())
    }

    fn dispersions() -> String {
        repo("docs/campaigns/zmap-dispersions.toml").to_str().unwrap().to_string()
    }

    /// The CSV's outcome column, counted, as the page's second line words it.
    fn summary_line(csv: &str) -> String {
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let col = header.iter().position(|h| *h == "outcome").unwrap();
        let words = [
            ("orbit", "orbit"),
            ("suborbital", "suborbital"),
            ("impact", "impact"),
            ("out-of-propellant", "out of propellant"),
            ("escape", "escape"),
            ("time-limit", "time limit"),
            ("no-lift-off", "no lift-off"),
            ("invalid", "invalid (not flown)"),
            ("error", "error"),
        ];
        let rows: Vec<&str> = csv.lines().skip(1).map(|l| l.split(',').nth(col).unwrap()).collect();
        let counts: Vec<String> = words
            .iter()
            .map(|(name, word)| (rows.iter().filter(|r| **r == *name).count(), word))
            .filter(|(n, _)| *n > 0)
            .map(|(n, w)| format!("{n} {w}"))
            .collect();
        format!("{} flights: {}", rows.len(), counts.join(", "))
    }

    #[test]
    fn a_one_parameter_sweep_draws_the_margin_against_it() {
        let dir = tempfile::tempdir().unwrap();
        // τ = 20 s runs out of propellant (it impacted before the weak-last-stage
        // circularisation fix), the others reach orbit: both outcomes on the page.
        let (csv, svg) = run(dir.path(), "s", "sweep", &["--vary", "mission.guidance.tau_s=20:200:5"]);
        let t = texts(&svg);
        for want in PANELS.iter().copied().chain([
            // The key as typed in the panel's title, in words and unit on its axis.
            "Propellant margin against mission.guidance.tau_s",
            "guidance tau (s) [mission.guidance.tau_s]",
            "propellant left (kg), flights in orbit",
            "apoapsis altitude (km)",
            "periapsis altitude (km)",
            "mean margin",
            "no margin (flight failed)",
            "orbit",
            // τ = 20 s falls far from the target (periapsis hundreds of km
            // below the surface): counted in the scatter's note, not drawn.
            "1 outside the range",
            "target",
        ]) {
            assert!(has(&t, want), "{want:?} missing from {t:?}");
        }
        assert!(t.iter().any(|x| x.starts_with("ascent sweep: Z-MAP") && x.contains("over mission.guidance.tau_s")));
        assert!(
            csv.contains(",out-of-propellant,") && csv.contains(",orbit,"),
            "the sweep crosses an outcome boundary"
        );
        assert!(has(&t, &summary_line(&csv)), "the page counts the CSV's rows: {:?}", summary_line(&csv));
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 2, "no temporary file left");
    }

    #[test]
    fn a_two_parameter_sweep_draws_a_heat_map() {
        let dir = tempfile::tempdir().unwrap();
        let args = ["--vary", "mission.guidance.tau_s=60:180:3", "--vary", "payload.mass_kg=0:1000:3"];
        let (csv, svg) = run(dir.path(), "s", "sweep", &args);
        let t = texts(&svg);
        for want in [
            "Propellant margin (kg) over the sweep",
            "guidance tau (s) [mission.guidance.tau_s]",
            "payload mass (kg) [payload.mass_kg]",
            "kg",
        ] {
            assert!(has(&t, want), "{want:?} missing from {t:?}");
        }
        assert!(!has(&t, "Outcomes"), "a sweep's fourth panel is the margin, not the outcome bars");
        assert!(has(&t, &summary_line(&csv)));
    }

    #[test]
    fn a_sweep_of_the_target_marks_no_target() {
        let dir = tempfile::tempdir().unwrap();
        let (_, svg) = run(dir.path(), "s", "sweep", &["--vary", "mission.target.apoapsis_m=80000:120000:2"]);
        let t = texts(&svg);
        assert!(has(&t, "Final orbit of each flight") && !has(&t, "target"), "{t:?}");
        assert!(!t.iter().any(|x| x.starts_with("Dispersions")), "a sweep has none to list");
    }

    #[test]
    fn a_monte_carlo_draws_outcome_bars_the_same_bytes_at_any_thread_count() {
        let dir = tempfile::tempdir().unwrap();
        let d = dispersions();
        let base = ["--dispersions", d.as_str(), "-n", "24", "--seed", "7"];
        let with = |threads: &'static str| [&base[..], &["--threads", threads]].concat();
        let (csv1, svg1) = run(dir.path(), "one", "montecarlo", &with("1"));
        let (csv2, svg2) = run(dir.path(), "two", "montecarlo", &with("2"));
        let (_, again) = run(dir.path(), "again", "montecarlo", &with("2"));
        assert_eq!(csv1, csv2);
        assert!(svg1 == svg2 && svg2 == again, "the same campaign draws the same bytes");
        let t = texts(&svg1);
        for want in PANELS.iter().copied().chain([
            "Outcomes",
            "flights",
            "target",
            // The Z-MAP flies due east from the equator: one inclination,
            // said so instead of one bar on a meaningless axis.
            "all 24 flights at 0.000 deg",
            // The dispersions as the file declares them.
            "Dispersions (6 fields; each flight flies the nominal value plus a deviation drawn so)",
            "stage[0].engines[0].mass_flow_kg_s: normal, σ 1 % of the nominal",
            "stage.core.engines[0].isp_vac_s: truncated normal, σ 0.5 %, within -1.5 % to 1.5 % of the nominal",
            "stage.upper.dry_mass_kg: uniform, -20 kg to 20 kg",
            "payload.mass_kg: normal, σ 10 kg",
            "aero.drag_coefficient: normal, σ 5 % of the nominal",
            "mission.guidance.tau_s: uniform, -3 s to 3 s",
        ]) {
            assert!(has(&t, want), "{want:?} missing from {t:?}");
        }
        assert!(!t.iter().any(|x| x.starts_with("Dispersions") && !x.contains("6 fields")));
        assert!(t.iter().any(|x| x.starts_with("ascent montecarlo: Z-MAP") && x.contains("6 dispersed fields")));
        assert!(has(&t, &summary_line(&csv1)));
        // Another seed, other flights, another page.
        let (_, other) = run(dir.path(), "other", "montecarlo", &["--dispersions", &d, "-n", "24", "--seed", "8"]);
        assert_ne!(svg1, other);
    }

    #[test]
    fn a_shard_draws_the_flights_it_flew() {
        let dir = tempfile::tempdir().unwrap();
        let d = dispersions();
        let (csv, svg) =
            run(dir.path(), "s", "montecarlo", &["--dispersions", &d, "-n", "30", "--seed", "3", "--shard", "1/3"]);
        let t = texts(&svg);
        assert!(t.iter().any(|x| x.ends_with("flights 10–19 of 30 (shard 1/3)")), "{t:?}");
        // Shard 1 writes no header: count its rows under the header of shard 0.
        let header = ascent()
            .args(["montecarlo", "--dispersions", &d, "-n", "30", "--seed", "3", "--shard", "0/3", "-o", "-"])
            .output()
            .unwrap();
        let header = String::from_utf8(header.stdout).unwrap();
        let header = header.lines().next().unwrap();
        assert!(has(&t, &summary_line(&format!("{header}\n{csv}"))));
        assert!(t.iter().any(|x| x.starts_with("10 flights: ")), "ten of thirty flights drawn");
    }

    #[test]
    fn the_page_goes_to_stdout_and_the_summary_to_stderr() {
        let d = dispersions();
        let out = ascent()
            .args(["montecarlo", "--dispersions", &d, "-n", "6", "--seed", "1", "--plot", "-"])
            .output()
            .unwrap();
        assert!(out.status.success());
        let svg = String::from_utf8(out.stdout).unwrap();
        assert!(has(&texts(&svg), "Outcomes"));
        assert!(String::from_utf8(out.stderr).unwrap().contains("success rate (orbit)"));
    }

    #[test]
    fn plot_is_refused_like_the_csv_output() {
        let dir = tempfile::tempdir().unwrap();
        let d = dispersions();
        let refused = |args: &[&str], says: &str| {
            ascent()
                .current_dir(dir.path())
                .args(args)
                .assert()
                .code(2)
                .stdout(predicate::str::is_empty())
                .stderr(predicate::str::contains(says.to_string()));
        };
        let vary = ["sweep", "--vary", "mission.guidance.tau_s=100:200:2"];
        refused(
            &[&vary[..], &["-o", "a.csv", "--plot", "a.csv"]].concat(),
            "--plot a.csv: is also the CSV output (-o)",
        );
        refused(&[&vary[..], &["-o", "a.csv", "--plot", "./a.csv"]].concat(), "is also the CSV output (-o)");
        // Without -o a sweep's CSV is on stdout.
        refused(&[&vary[..], &["--plot", "-"]].concat(), "--plot -: the CSV already goes to stdout");
        let mc = ["montecarlo", "--dispersions", &d, "-n", "2", "--seed", "1"];
        refused(&[&mc[..], &["-o", "-", "--plot", "-"]].concat(), "--plot -: the CSV already goes to stdout (-o -)");
        refused(&[&mc[..], &["--summary-json", "s.json", "--plot", "s.json"]].concat(), "--summary-json");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0, "nothing written");
        // The vehicle file is never the page.
        let v = dir.path().join("v.toml");
        fs::copy(repo("vehicles/zmap.toml"), &v).unwrap();
        let original = fs::read(&v).unwrap();
        refused(&["sweep", "v.toml", "--vary", "mission.guidance.tau_s=100:200:2", "--plot", "v.toml"], "vehicle file");
        assert_eq!(fs::read(&v).unwrap(), original);
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}

#[cfg(not(feature = "plot"))]
#[test]
fn plot_is_refused_without_the_feature() {
    use predicates::prelude::*;
    let dir = tempfile::tempdir().unwrap();
    let d = crate::repo("docs/campaigns/zmap-dispersions.toml");
    let d = d.to_str().unwrap();
    for args in [
        &["sweep", "--vary", "mission.guidance.tau_s=100:200:2", "-o", "a.csv", "--plot", "f.svg"][..],
        &["montecarlo", "--dispersions", d, "-n", "2", "--seed", "1", "--plot", "f.svg"][..],
    ] {
        crate::ascent()
            .current_dir(dir.path())
            .args(args)
            .assert()
            .code(2)
            .stdout(predicate::str::is_empty())
            .stderr(predicate::str::contains("built without its `plot` feature"));
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

//! `bspaint stability`: hard cases against every method, and a verdict for each.

use std::io::Write;

use clap::{Args, ValueEnum};

use bspaint::lab::stability::{Case, Methods, StabilityRow, cases, run_case};
use bspaint::{Method, scene};

use super::CliError;
use super::progress::bar;

/// Arguments of `bspaint stability`.
#[derive(Args, Debug)]
pub struct StabilityArgs {
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    format: Format,

    /// Leave out the 100,000-level staircase (whose build takes seconds).
    #[arg(long)]
    quick: bool,

    /// Run only the cases with these names (see the table for the names).
    #[arg(long = "case", value_name = "NAME")]
    only: Vec<String>,
}

/// `--format`.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    /// A table per case, then a summary of methods against cases.
    Text,
    /// An array of rows, one per case and method.
    Json,
}

/// Runs the cases and prints the tables (or JSON).
pub fn run(args: &StabilityArgs) -> Result<(), CliError> {
    let chosen: Vec<Case> = cases(args.quick)
        .into_iter()
        .filter(|c| args.only.is_empty() || args.only.iter().any(|n| n == c.name))
        .collect();
    if chosen.is_empty() {
        return Err(CliError::Usage("no case has that name".into()));
    }
    let runs: usize = chosen
        .iter()
        .map(|c| match &c.methods {
            Methods::All => Method::catalogue().len(),
            Methods::Only(m) => m.len(),
        })
        .sum();
    let progress = bar(runs as u64, "method runs");
    let mut rows = Vec::new();
    for case in &chosen {
        progress.set_message(case.name);
        rows.extend(run_case(case, |_| progress.inc(1))?);
    }
    progress.finish_and_clear();
    match args.format {
        Format::Json => {
            let stdout = std::io::stdout();
            let mut out = stdout.lock();
            serde_json::to_writer_pretty(&mut out, &rows)
                .map_err(|e| CliError::Stdout(e.into()))?;
            writeln!(out).map_err(CliError::Stdout)?;
        }
        Format::Text => print_text(&chosen, &rows),
    }
    Ok(())
}

fn print_text(chosen: &[Case], rows: &[StabilityRow]) {
    for case in chosen {
        let mine: Vec<&StabilityRow> = rows.iter().filter(|r| r.case == case.name).collect();
        let tolerance = scene::load(&case.scene, &Default::default())
            .map(|s| s.tolerance().get())
            .unwrap_or(0.0);
        println!(
            "{} ({}): {}; reference {}; tolerance {tolerance:.2e}",
            case.name, case.scene, case.about, case.reference
        );
        println!(
            "  {:<30} {:>10} {:>9} {:>7} {:>9} {:>8} {:>10} {:>9}  verdict",
            "method",
            "interior%",
            "total%",
            "max_err",
            "fragments",
            "depth",
            "build_ms",
            "frame_ms"
        );
        let dash = |v: Option<String>| v.unwrap_or_else(|| "-".to_owned());
        for r in mine {
            let depth = dash(r.max_depth.map(|d| d.to_string()));
            let build = dash(r.build_ms.map(|b| format!("{b:.1}")));
            let error = dash(r.max_error.map(|e| e.to_string()));
            println!(
                "  {:<30} {:>10.4} {:>9.4} {:>7} {:>9} {:>8} {:>10} {:>9.2}  {}",
                r.method,
                r.worst_interior * 100.0,
                r.worst_total * 100.0,
                error,
                r.fragments,
                depth,
                build,
                r.frame_ms,
                r.verdict
            );
        }
        println!();
    }
    print_summary(chosen, rows);
}

/// Methods down, cases across: the verdicts at a glance.
fn print_summary(chosen: &[Case], rows: &[StabilityRow]) {
    let mut methods: Vec<&str> = Vec::new();
    for r in rows {
        if !methods.contains(&r.method.as_str()) {
            methods.push(&r.method);
        }
    }
    println!("summary (worst interior mismatch over the views; ok = exactly right):");
    // Each column as wide as its case's name, so that no two names read the same.
    let width = |case: &Case| case.name.len().max(7);
    print!("  {:<30}", "method");
    for case in chosen {
        print!(" {:>w$}", case.name, w = width(case));
    }
    println!();
    for method in methods {
        print!("  {method:<30}");
        for case in chosen {
            let cell = rows
                .iter()
                .find(|r| r.case == case.name && r.method == method)
                .map_or("-".to_owned(), |r| match r.verdict.as_str() {
                    "right" => "ok".to_owned(),
                    "reference" => "ref".to_owned(),
                    _ => format!("{:.2}%", r.worst_interior * 100.0),
                });
            print!(" {cell:>w$}", w = width(case));
        }
        println!();
    }
    let wrong_bsp = rows
        .iter()
        .filter(|r| r.method.starts_with("bsp/") && r.verdict.starts_with("WRONG"))
        .count();
    println!(
        "bsp_wrong={wrong_bsp} cases={} rows={}",
        chosen.len(),
        rows.len()
    );
}

//! `master reference` and `master export-ssp`: files for other tools.

use super::prelude::*;

pub fn reference(out: &Path, step: f64, stop_time: f64) -> Result<()> {
    let n = cosim::system::step_count(0.0, stop_time, step)
        .map_err(|why| Error::config("reference", why))?;
    let columns: Vec<String> = [
        "time", "q_ref_1", "q_ref_2", "q_ref_3", "qd_ref_1", "qd_ref_2", "qd_ref_3",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let samples = master::reference::samples(&delta::RobotParams::default(), 0.0, step, n)?;
    let mut data = Vec::with_capacity((n + 1) * 7);
    for (k, r) in samples.iter().enumerate() {
        data.push(k as f64 * step);
        data.extend_from_slice(r);
    }
    output::write_csv(out, &columns, &data)?;
    say!("wrote {} ({} rows)", out.display(), n + 1);
    Ok(())
}

/// `master export-ssp`: the system of the arguments as an SSP 1.0 archive.
pub fn export_ssp(args: &SystemArgs, out: &Path) -> Result<bool> {
    master::logcapture::install();
    master::logcapture::set_echo(args.verbose);
    let config = load_system(args)?;
    let e = cosim::ssp::export(&config, out)?;
    for (to, from, value) in &e.parameter_values {
        say!("{to} = {value:?} (the value of {from} at the start time)");
    }
    say!(
        "wrote {} ({} components, {} connections)",
        e.path.display(),
        e.components,
        e.connections
    );
    Ok(true)
}

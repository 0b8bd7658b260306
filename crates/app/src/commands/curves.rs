//! `hysfric curves`.

use crate::cli::CurvesArgs;
use crate::curves::{curves as master_curves, write_curves};
use crate::error::AppError;

/// Writes a material's master curves at `--temps` and prints E', E'', tan δ at 100 and 900 Hz.
pub fn curves(args: CurvesArgs) -> Result<(), AppError> {
    let invalid = |e: material::MaterialError| AppError::Invalid(e.to_string());
    let spec = material::spec::MaterialSpec::load(&args.material).map_err(invalid)?;
    let lv = spec.linear_viscoelastic(args.material.parent()).map_err(invalid)?;
    let name = super::stem(Some(&args.material), "material");
    let dir = super::out_dir(args.out, &name);
    let points = master_curves(&lv, &args.temperatures.temps)?;
    write_curves(
        &dir,
        &points,
        &args.temperatures.temps,
        &format!("{name}: master curves"),
    )?;
    for &t in &args.temperatures.temps {
        for f in [100.0, 900.0] {
            let m = lv.tensile_modulus(f, t).map_err(invalid)?;
            println!(
                "{t:>7} °C {f:>5} Hz: E' = {:.4e} MPa, E'' = {:.4e} MPa, tan δ = {:.4}",
                m.storage,
                m.loss,
                m.tan_delta()
            );
        }
    }
    println!("written   {}/curves.csv, {}/curves.svg", dir.display(), dir.display());
    Ok(())
}

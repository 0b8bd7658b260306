//! Serde description of a material, as written in scene and material files (RON).
//!
//! ```
//! use material::spec::MaterialSpec;
//! let m = MaterialSpec::from_ron("NeoHooke(c10_mpa: 1.5, bulk_mpa: 3000.0)", "inline").unwrap();
//! assert!(m.build(25.0, None).is_ok());
//! let v = MaterialSpec::from_ron(
//!     "Viscoelastic(base: NeoHooke(c10_mpa: 16.667, bulk_mpa: 33333.0), prony: [(fraction: 0.9, tau_s: 1.5915e-3)], \
//!      shift: Wlf(c1: 17.4, c2_c: 51.6, tref_c: -45.0))",
//!     "inline",
//! )
//! .unwrap();
//! assert!(v.build(25.0, None).is_ok());
//! ```

use std::path::{Path, PathBuf};

use fe_core::Constitutive;
use serde::{Deserialize, Serialize};

use crate::error::MaterialError;
use crate::linear_viscoelastic::LinearViscoelastic;
use crate::prony::{PronySeries, PronyTerm};
use crate::shift::Shift;
use crate::viscoelastic::Viscoelastic;
use crate::{LinearElastic, MooneyRivlin, NeoHooke};

/// The instantaneous (glassy) hyperelastic base of a viscoelastic rubber.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum BaseSpec {
    /// `c10 (Ī1 − 3) + K/2 (J − 1)²`.
    NeoHooke {
        /// c10, MPa.
        c10_mpa: f64,
        /// Bulk modulus K, MPa.
        bulk_mpa: f64,
    },
    /// `c10 (Ī1 − 3) + c01 (Ī2 − 3) + K/2 (J − 1)²`.
    MooneyRivlin {
        /// c10, MPa.
        c10_mpa: f64,
        /// c01, MPa.
        c01_mpa: f64,
        /// Bulk modulus K, MPa.
        bulk_mpa: f64,
    },
}

impl BaseSpec {
    /// The base as a Mooney-Rivlin law (neo-Hooke: c01 = 0).
    pub fn build(&self) -> Result<MooneyRivlin, MaterialError> {
        match *self {
            BaseSpec::NeoHooke { c10_mpa, bulk_mpa } => Ok(NeoHooke::new(c10_mpa, bulk_mpa)?.0),
            BaseSpec::MooneyRivlin {
                c10_mpa,
                c01_mpa,
                bulk_mpa,
            } => MooneyRivlin::new(c10_mpa, c01_mpa, bulk_mpa),
        }
    }
}

/// A material law and its parameters (MPa, s, °C).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum MaterialSpec {
    /// Small-strain linear elasticity (geometrically linear).
    Elastic {
        /// Young's modulus E, MPa.
        youngs_mpa: f64,
        /// Poisson's ratio ν ∈ (−1, 0.5).
        poisson: f64,
    },
    /// Compressible neo-Hookean solid, `W = c10 (Ī1 − 3) + K/2 (J − 1)²`.
    NeoHooke {
        /// c10, MPa (shear modulus 2 c10).
        c10_mpa: f64,
        /// Bulk modulus K, MPa.
        bulk_mpa: f64,
    },
    /// Mooney-Rivlin solid, `W = c10 (Ī1 − 3) + c01 (Ī2 − 3) + K/2 (J − 1)²`.
    MooneyRivlin {
        /// c10, MPa.
        c10_mpa: f64,
        /// c01, MPa.
        c01_mpa: f64,
        /// Bulk modulus K, MPa.
        bulk_mpa: f64,
    },
    /// Finite-strain generalized Maxwell rubber: instantaneous base, Prony terms at `tref`,
    /// optional temperature shift.
    Viscoelastic {
        /// The instantaneous (glassy) response.
        base: BaseSpec,
        /// `(fraction: e_i, tau_s: τ_i)`; `e∞ = 1 − Σ e_i`.
        prony: Vec<PronyTerm>,
        /// `Wlf(c1, c2_c, tref_c)` or `Arrhenius(activation_kj_mol, tref_c)`; absent: no shift.
        #[serde(default)]
        shift: Option<Shift>,
    },
    /// A material file (RON), relative to the file that names it.
    File {
        /// Path of the material file.
        path: PathBuf,
    },
}

/// The RON options hysfric reads files with: `Some(..)` may be left out.
pub fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

impl MaterialSpec {
    /// Parses RON text; `origin` names the source in errors (with line and column).
    pub fn from_ron(text: &str, origin: &str) -> Result<Self, MaterialError> {
        ron_options().from_str(text).map_err(|e| {
            MaterialError::Invalid(format!(
                "{origin}:{}:{}: {}",
                e.span.start.line, e.span.start.col, e.code
            ))
        })
    }

    /// Reads a material file.
    pub fn load(path: &Path) -> Result<Self, MaterialError> {
        let text = fe_core::input_file::read_text(path)
            .map_err(|e| MaterialError::Invalid(format!("material file {}: {e}", path.display())))?;
        Self::from_ron(&text, &path.display().to_string())
    }

    /// Follows `File` references (relative to `base_dir`) to a concrete description and the
    /// directory it came from.
    pub fn resolve(&self, base_dir: Option<&Path>) -> Result<(MaterialSpec, Option<PathBuf>), MaterialError> {
        let mut spec = self.clone();
        let mut dir = base_dir.map(Path::to_path_buf);
        for _ in 0..8 {
            match spec {
                MaterialSpec::File { path } => {
                    let full = match &dir {
                        Some(d) if path.is_relative() => d.join(&path),
                        _ => path.clone(),
                    };
                    spec = Self::load(&full)?;
                    dir = full.parent().map(Path::to_path_buf);
                }
                other => return Ok((other, dir)),
            }
        }
        Err(MaterialError::Invalid(
            "material files refer to each other more than 8 levels deep".into(),
        ))
    }

    /// Builds the law at temperature `temperature_c` (°C); `File` paths are relative to
    /// `base_dir`.
    pub fn build(&self, temperature_c: f64, base_dir: Option<&Path>) -> Result<Box<dyn Constitutive>, MaterialError> {
        let (spec, _) = self.resolve(base_dir)?;
        Ok(match spec {
            MaterialSpec::Elastic { youngs_mpa, poisson } => Box::new(LinearElastic::new(youngs_mpa, poisson)?),
            MaterialSpec::NeoHooke { c10_mpa, bulk_mpa } => Box::new(NeoHooke::new(c10_mpa, bulk_mpa)?),
            MaterialSpec::MooneyRivlin {
                c10_mpa,
                c01_mpa,
                bulk_mpa,
            } => Box::new(MooneyRivlin::new(c10_mpa, c01_mpa, bulk_mpa)?),
            MaterialSpec::Viscoelastic { base, prony, shift } => Box::new(Viscoelastic::new(
                base.build()?,
                PronySeries::new(&prony)?,
                shift,
                temperature_c,
            )?),
            MaterialSpec::File { .. } => unreachable!("resolved above"),
        })
    }

    /// The small-strain viscoelastic functions (elastic laws: no Prony terms).
    pub fn linear_viscoelastic(&self, base_dir: Option<&Path>) -> Result<LinearViscoelastic, MaterialError> {
        let (spec, _) = self.resolve(base_dir)?;
        let elastic = |shear: f64, bulk: f64| LinearViscoelastic {
            shear,
            bulk,
            prony: PronySeries::default(),
            shift: None,
        };
        Ok(match spec {
            MaterialSpec::Elastic { youngs_mpa, poisson } => {
                let m = LinearElastic::new(youngs_mpa, poisson)?;
                elastic(m.shear, m.bulk)
            }
            MaterialSpec::NeoHooke { c10_mpa, bulk_mpa } => {
                let m = NeoHooke::new(c10_mpa, bulk_mpa)?;
                elastic(2.0 * m.0.c10, m.0.bulk)
            }
            MaterialSpec::MooneyRivlin {
                c10_mpa,
                c01_mpa,
                bulk_mpa,
            } => {
                let m = MooneyRivlin::new(c10_mpa, c01_mpa, bulk_mpa)?;
                elastic(2.0 * (m.c10 + m.c01), m.bulk)
            }
            MaterialSpec::Viscoelastic { base, prony, shift } => {
                let b = base.build()?;
                if let Some(s) = &shift {
                    s.validate()?;
                }
                LinearViscoelastic {
                    shear: 2.0 * (b.c10 + b.c01),
                    bulk: b.bulk,
                    prony: PronySeries::new(&prony)?,
                    shift,
                }
            }
            MaterialSpec::File { .. } => unreachable!("resolved above"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn material_files_resolve_relative_paths() {
        let dir = std::env::temp_dir().join(format!("hysfric-material-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        std::fs::write(dir.join("sub/a.ron"), "File(path: \"b.ron\")").unwrap();
        std::fs::write(
            dir.join("sub/b.ron"),
            "// comment\nNeoHooke(c10_mpa: 1.0, bulk_mpa: 100.0)",
        )
        .unwrap();
        let spec = MaterialSpec::File {
            path: "sub/a.ron".into(),
        };
        let law = spec.build(25.0, Some(&dir)).unwrap();
        assert_eq!(law.instantaneous_shear_modulus(), 2.0);
        std::fs::write(dir.join("loop.ron"), "File(path: \"loop.ron\")").unwrap();
        assert!(MaterialSpec::File {
            path: "loop.ron".into()
        }
        .build(25.0, Some(&dir))
        .is_err());
        let e = MaterialSpec::File {
            path: "missing.ron".into(),
        }
        .build(25.0, Some(&dir))
        .err()
        .unwrap();
        assert!(e.to_string().contains("missing.ron"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn viscoelastic_spec_handles_errors() {
        let text = |prony: &str, shift: &str| {
            format!("Viscoelastic(base: NeoHooke(c10_mpa: 1.0, bulk_mpa: 1e3), prony: [{prony}], shift: {shift})")
        };
        let wlf = "Wlf(c1: 17.4, c2_c: 51.6, tref_c: -45.0)";
        for (p, s, t, what) in [
            ("(fraction: 0.5, tau_s: -1.0)", wlf, 25.0, "tau_s"),
            ("(fraction: 1.5, tau_s: 1.0)", wlf, 25.0, "fraction"),
            (
                "(fraction: 0.6, tau_s: 1.0), (fraction: 0.6, tau_s: 2.0)",
                wlf,
                25.0,
                "sum",
            ),
            ("(fraction: 0.5, tau_s: 1.0)", wlf, -100.0, "singularity"),
        ] {
            let spec = MaterialSpec::from_ron(&text(p, s), "t").unwrap();
            let e = spec.build(t, None).err().unwrap().to_string();
            assert!(e.contains(what), "{e}");
        }
        let mr = MaterialSpec::from_ron(
            "Viscoelastic(base: MooneyRivlin(c10_mpa: 0.0, c01_mpa: 0.0, bulk_mpa: 1e3), prony: [])",
            "t",
        )
        .unwrap();
        assert!(mr.build(25.0, None).err().unwrap().to_string().contains("c10 + c01"));
        assert!(MaterialSpec::from_ron("NeoHooke(c10_mpa: 1.0)", "f.ron")
            .unwrap_err()
            .to_string()
            .starts_with("f.ron:1:"));
    }
}

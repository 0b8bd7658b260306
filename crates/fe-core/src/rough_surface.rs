//! The `RoughSurface` port: a rigid, periodic counter-surface `y = s(x)`.

/// A rigid periodic profile `y = s(x)` (µm), periodic with [`RoughSurface::period`].
///
/// ```
/// use fe_core::RoughSurface;
/// struct Flat;
/// impl RoughSurface for Flat {
///     fn describe(&self) -> String { "flat".into() }
///     fn period(&self) -> f64 { 10.0 }
///     fn shortest_wavelength(&self) -> f64 { 10.0 }
///     fn height(&self, _x: f64) -> f64 { 0.0 }
///     fn slope(&self, _x: f64) -> f64 { 0.0 }
///     fn second_derivative(&self, _x: f64) -> f64 { 0.0 }
///     fn max_height(&self) -> f64 { 0.0 }
/// }
/// assert_eq!(Flat.height(3.0), 0.0);
/// ```
pub trait RoughSurface: Send + Sync {
    /// A one-line description for `hysfric check` and logs.
    fn describe(&self) -> String;
    /// Period of the profile = width of the rubber cell, µm.
    fn period(&self) -> f64;
    /// The shortest wavelength in the profile, µm (for the mesh-resolution check).
    fn shortest_wavelength(&self) -> f64;
    /// Height `s(x)`, µm.
    fn height(&self, x: f64) -> f64;
    /// Slope `s'(x)`.
    fn slope(&self, x: f64) -> f64;
    /// Second derivative `s''(x)`, 1/µm.
    fn second_derivative(&self, x: f64) -> f64;
    /// `max_x s(x)`, µm: the asperity top, reference for the penetration depth.
    fn max_height(&self) -> f64;
    /// Peak-to-valley height `max s − min s`, µm (default: sampled at 4096 points).
    fn peak_to_valley(&self) -> f64 {
        let n = 4096;
        let min = (0..n)
            .map(|i| self.height(self.period() * i as f64 / n as f64))
            .fold(f64::INFINITY, f64::min);
        self.max_height() - min
    }
}

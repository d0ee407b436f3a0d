//! Figures: minimal SVG plots (no plotting dependency).
pub mod plot;

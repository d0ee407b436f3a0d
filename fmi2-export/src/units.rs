//! The units the project's FMUs may declare, with their SI base-unit exponents
//! (`<BaseUnit kg m s A K mol cd rad factor offset>` of FMI 2.0 section 2.2.2).

/// One unit: its name and base-unit exponents.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitDef {
    /// Unit name as used in `unit="..."`.
    pub name: &'static str,
    /// Exponent of kg.
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Exponent of rad.
    pub rad: i32,
}

const fn unit(name: &'static str, kg: i32, m: i32, s: i32, rad: i32) -> UnitDef {
    UnitDef {
        name,
        kg,
        m,
        s,
        rad,
    }
}

/// The catalogue. A variable whose unit is not here fails the table check.
pub const UNITS: &[UnitDef] = &[
    unit("1", 0, 0, 0, 0),
    unit("s", 0, 0, 1, 0),
    unit("1/s", 0, 0, -1, 0),
    unit("m", 0, 1, 0, 0),
    unit("m/s", 0, 1, -1, 0),
    unit("m/s2", 0, 1, -2, 0),
    unit("kg", 1, 0, 0, 0),
    unit("kg.m2", 1, 2, 0, 0),
    unit("rad", 0, 0, 0, 1),
    unit("rad/s", 0, 0, -1, 1),
    unit("rad/s2", 0, 0, -2, 1),
    unit("N.m", 1, 2, -2, 0),
    unit("N.m/rad", 1, 2, -2, -1),
    unit("N.m.s/rad", 1, 2, -1, -1),
    unit("1/rad", 0, 0, 0, -1),
    unit("s/rad", 0, 0, 1, -1),
    unit("N.m/(rad.s)", 1, 2, -3, -1),
];

/// Looks a unit up by name.
pub fn find(name: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|u| u.name == name)
}

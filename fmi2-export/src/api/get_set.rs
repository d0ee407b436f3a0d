//! Getting and setting variable values: `fmi2Get/SetReal`, `Integer`, `Boolean`, `String`.

use crate::instance::Failure;
use crate::model::Fmi2Model;
use crate::state::Function;
use crate::types::*;
use crate::vars::TypeKind;

use super::boundary::*;

macro_rules! getter {
    ($(#[$doc:meta])* $fn_name:ident, $function:ident, $c_ty:ty, $kind:ident, |$inst:ident, $vr:ident| $get:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `vr` and `value` are null or hold `nvr` elements.
        pub unsafe fn $fn_name<M: Fmi2Model>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *mut $c_ty,
        ) -> Fmi2Status {
            // SAFETY: forwarded contract.
            unsafe {
                call::<M>(
                    c,
                    Function::$function,
                    || format!("nvr={nvr}, vr={}", list(slice(vr, nvr, "vr").unwrap_or(&[]))),
                    |$inst| {
                        let vrs = slice(vr, nvr, "vr")?;
                        let values = slice_mut(value, nvr, "value")?;
                        for (&$vr, v) in vrs.iter().zip(values.iter_mut()) {
                            $inst.checked($vr, TypeKind::$kind, false)?;
                            *v = ($get).map_err(|e| Failure::from(e).with_context::<M>($vr))?;
                        }
                        Ok(Fmi2Status::Ok)
                    },
                )
            }
        }
    };
}

impl Failure {
    /// The failure of a model's get or set, naming the variable of `vr` (a value reference that
    /// [`crate::instance::Instance::checked`] accepted, so it has a row in the table).
    #[cold]
    fn with_context<M: Fmi2Model>(mut self, vr: Fmi2ValueReference) -> Self {
        let name = M::VARIABLES.get(vr as usize).map_or("?", |s| s.name);
        self.message = format!("variable \"{name}\": {}", self.message);
        self
    }
}

/// `fmi2GetReal`: the value references are checked first, then the model reads them all
/// ([`Fmi2Model::get_reals`]); every value returned is finite, else `fmi2Error` naming the
/// variable.
///
/// # Safety
/// `vr` and `value` are null or hold `nvr` elements.
pub unsafe fn get_real<M: Fmi2Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::GetReal,
            || {
                format!(
                    "nvr={nvr}, vr={}",
                    list(slice(vr, nvr, "vr").unwrap_or(&[]))
                )
            },
            |inst| {
                let vrs = slice(vr, nvr, "vr")?;
                let values = slice_mut(value, nvr, "value")?;
                inst.check_reals(vrs, false)?;
                inst.model
                    .get_reals(vrs, values)
                    .map_err(|(i, e)| Failure::from(e).with_context::<M>(vrs[i]))?;
                if all_finite(values) {
                    Ok(Fmi2Status::Ok)
                } else {
                    Err(not_finite::<M>(vrs, values))
                }
            },
        )
    }
}

/// Whether every value is finite: one pass without an early exit, which the compiler turns
/// into a few vector instructions (this runs on every value of every fmi2Get/SetReal).
#[inline]
fn all_finite(values: &[f64]) -> bool {
    values.iter().fold(true, |finite, x| finite & x.is_finite())
}

/// The failure of the first Real value that is not finite, naming its variable.
#[cold]
#[inline(never)]
fn not_finite<M: Fmi2Model>(vrs: &[Fmi2ValueReference], values: &[f64]) -> Failure {
    let i = values.iter().position(|x| !x.is_finite()).unwrap_or(0);
    let x = values.get(i).copied().unwrap_or(f64::NAN);
    Failure::from(crate::ModelError::error(format!(
        "value {x:?} is not finite"
    )))
    .with_context::<M>(vrs.get(i).copied().unwrap_or(0))
}

getter!(
    /// `fmi2GetInteger`.
    get_integer, GetInteger, Fmi2Integer, Integer, |inst, vr| inst.model.get_integer(vr)
);
getter!(
    /// `fmi2GetBoolean`.
    get_boolean, GetBoolean, Fmi2Boolean, Boolean, |inst, vr| {
        inst.model.get_boolean(vr).map(|b| if b { FMI2_TRUE } else { FMI2_FALSE })
    }
);

/// `fmi2GetString`: these models have no String variables, so any value reference is an error.
///
/// # Safety
/// `vr` and `value` are null or hold `nvr` elements.
pub unsafe fn get_string<M: Fmi2Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::GetString,
            || format!("nvr={nvr}"),
            |inst| {
                let vrs = slice(vr, nvr, "vr")?;
                let _ = slice_mut(value, nvr, "value")?;
                for &r in vrs {
                    inst.variable(r, TypeKind::String)?;
                }
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

macro_rules! setter {
    ($(#[$doc:meta])* $fn_name:ident, $function:ident, $c_ty:ty, $kind:ident, |$inst:ident, $vr:ident, $v:ident| $set:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `vr` and `value` are null or hold `nvr` elements.
        pub unsafe fn $fn_name<M: Fmi2Model>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *const $c_ty,
        ) -> Fmi2Status {
            // SAFETY: forwarded contract.
            unsafe {
                call::<M>(
                    c,
                    Function::$function,
                    || {
                        format!(
                            "nvr={nvr}, vr={}, value={}",
                            list(slice(vr, nvr, "vr").unwrap_or(&[])),
                            list(slice(value, nvr, "value").unwrap_or(&[]))
                        )
                    },
                    |$inst| {
                        let vrs = slice(vr, nvr, "vr")?;
                        let values = slice(value, nvr, "value")?;
                        for (&$vr, &$v) in vrs.iter().zip(values.iter()) {
                            $inst.checked($vr, TypeKind::$kind, true)?;
                            ($set).map_err(|e| Failure::from(e).with_context::<M>($vr))?;
                        }
                        Ok(Fmi2Status::Ok)
                    },
                )
            }
        }
    };
}

/// `fmi2SetReal`: every value reference is checked (type, and settable in the current state)
/// and every value must be finite before the model writes any ([`Fmi2Model::set_reals`]); NaN
/// and infinite values are `fmi2Error` naming the variable.
///
/// # Safety
/// `vr` and `value` are null or hold `nvr` elements.
pub unsafe fn set_real<M: Fmi2Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::SetReal,
            || {
                format!(
                    "nvr={nvr}, vr={}, value={}",
                    list(slice(vr, nvr, "vr").unwrap_or(&[])),
                    list(slice(value, nvr, "value").unwrap_or(&[]))
                )
            },
            |inst| {
                let vrs = slice(vr, nvr, "vr")?;
                let values = slice(value, nvr, "value")?;
                inst.check_reals(vrs, true)?;
                if !all_finite(values) {
                    return Err(not_finite::<M>(vrs, values));
                }
                inst.model
                    .set_reals(vrs, values)
                    .map_err(|(i, e)| Failure::from(e).with_context::<M>(vrs[i]))?;
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

setter!(
    /// `fmi2SetInteger`.
    set_integer, SetInteger, Fmi2Integer, Integer, |inst, vr, v| inst.model.set_integer(vr, v)
);
setter!(
    /// `fmi2SetBoolean`.
    set_boolean, SetBoolean, Fmi2Boolean, Boolean, |inst, vr, v| {
        inst.model.set_boolean(vr, v != FMI2_FALSE)
    }
);

/// `fmi2SetString`: these models have no String variables.
///
/// # Safety
/// `vr` and `value` are null or hold `nvr` elements.
pub unsafe fn set_string<M: Fmi2Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::SetString,
            || format!("nvr={nvr}"),
            |inst| {
                let vrs = slice(vr, nvr, "vr")?;
                let _ = slice(value, nvr, "value")?;
                for &r in vrs {
                    inst.variable(r, TypeKind::String)?;
                }
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

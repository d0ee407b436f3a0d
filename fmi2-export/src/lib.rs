//! # fmi2-export: the FMI 2.0 export layer of this project
//!
//! One implementation of the FMI 2.0 C API (common, Model Exchange and Co-Simulation functions),
//! shared by every FMU of the workspace. A model implements [`Fmi2Model`] in plain Rust (value
//! references, `Result`s, no pointers) and exports itself with one line:
//!
//! ```ignore
//! fmi2_export::export_fmi2!(MyModel);
//! ```
//!
//! The layer then provides, for every instance:
//! - the FMI 2.0 state machine ([`state`]): a call the standard forbids in the current state
//!   returns `fmi2Error` and logs why;
//! - null-pointer, count, value-reference, type and finiteness checks on every argument;
//! - a panic boundary around every exported function (no panic crosses the ABI);
//! - logging through the importer's callback with categories ([`logger`]);
//! - `fmi2Reset`, FMU-state get/set/free and a versioned, checksummed serialization
//!   ([`fmu_state`]);
//! - the modelDescription.xml, rendered from the same variable table ([`xml`]), with a GUID that
//!   changes exactly when the interface does;
//! - for a model configured by files in its resources folder (crate `fmu-fis`), the hook
//!   [`Fmi2Model::instantiate_with`] and the URI decoding of `fmuResourceLocation`
//!   ([`resources`]).
//!
//! There is no global mutable state: any number of instances can live in one process, each used
//! from whichever thread (one call at a time per instance, as the standard requires).

pub mod api;
pub mod fmu_state;
pub mod instance;
pub mod logger;
pub mod model;
pub mod resources;
pub mod state;
#[cfg(feature = "testing")]
pub mod testing;
pub mod types;
pub mod units;
pub mod vars;
pub mod xml;

pub use model::{EventUpdate, Fmi2Model, InstantiateArgs, ModelError, ModelInfo, ModelResult};
pub use vars::{Causality, Initial, ScalarType, VarSpec, Variability};

/// Exports every FMI 2.0 function for the model type `$model` (which implements
/// [`Fmi2Model`]). Use it once, in the cdylib crate of the FMU. The shims are generated from
/// the function table [`fmi2_functions!`].
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        $crate::fmi2_functions!([$crate::__fmi2_export_shims] $model);
    };
}

/// The exported `extern "C"` shims of [`export_fmi2!`], from the rows of [`fmi2_functions!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_export_shims {
    (
        ($model:ty)
        free { $($fc:ident = $fb:ident () -> $fr:ty;)* }
        instantiate { $($ic:ident = $ib:ident ($($ia:ident : $it:ty),*) -> $ir:ty;)* }
        $($section:ident {
            $($v:ident : $c:ident = $b:ident ($($a:ident : $t:ty),*) -> $r:ty, allowed $mask:expr;)*
        })*
    ) => {
        #[allow(clippy::missing_safety_doc, clippy::unused_unit, unused_unsafe)]
        pub mod fmi2_abi {
            use super::*;
            use $crate::types::*;
            type M = $model;

            $(
                #[unsafe(no_mangle)]
                pub extern "C" fn $fc() -> $fr {
                    $crate::api::$fb()
                }
            )*
            $(
                #[unsafe(no_mangle)]
                pub unsafe extern "C" fn $ic($($ia: $it),*) -> $ir {
                    // SAFETY: the importer passes arguments valid as the standard describes.
                    unsafe { $crate::api::$ib::<M>($($ia),*) }
                }
            )*
            $($(
                #[unsafe(no_mangle)]
                pub unsafe extern "C" fn $c($($a: $t),*) -> $r {
                    // SAFETY: the importer passes arguments valid as the standard describes.
                    unsafe { $crate::api::$b::<M>($($a),*) }
                }
            )*)*
        }
    };
}

/// Test support for fault-injection FMUs (`fmu-faulty`), never called by a real model: ends
/// the process with a segmentation fault, as a faulty third-party FMU would. Never returns.
pub fn crash_with_segfault_for_tests() -> ! {
    let address = std::ptr::null_mut::<u8>().wrapping_add(16);
    // SAFETY: none, on purpose: this is the deliberate crash. The first page is never mapped
    // on Linux (vm.mmap_min_addr), so the volatile write faults and the process dies by SIGSEGV.
    unsafe { address.write_volatile(1) };
    std::process::abort()
}

//! A run through the C ABI allocates nothing once the machine is warm (the cue wrappers, the
//! choice and the reason buffers are reused).

#![allow(unsafe_code, reason = "a counting allocator and the C ABI")]
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::ffi::{CString, c_char, c_void};
use std::ptr::null_mut;
use std::sync::atomic::{AtomicUsize, Ordering};

use satisfice_c::*;

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator, counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

unsafe extern "C" fn ones(
    _user: *mut c_void,
    _choice: *const u32,
    n: usize,
    _rng: *mut SatisficeRng,
    values: *mut f64,
    _message: *mut c_char,
    _capacity: usize,
) -> i32 {
    for i in 0..n {
        unsafe { *values.add(i) = (i % 3) as f64 };
    }
    0
}

#[test]
fn a_warm_machine_runs_without_allocating() {
    let (mut catalog, mut program, mut binding, mut machine) =
        (null_mut(), null_mut(), null_mut(), null_mut());
    let id = CString::new("decide_on_room").unwrap();
    let names: Vec<CString> = ["/visited", "/habits", "/doorway_status", "/distance"]
        .map(|n| CString::new(n).unwrap())
        .into();
    let ptrs: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
    let cues = [SatisficeCue {
        evaluate: Some(ones),
        user: null_mut(),
    }; 4];
    unsafe {
        satisfice_catalog_shipped(&mut catalog, null_mut());
        satisfice_catalog_compile(catalog, id.as_ptr(), &mut program, null_mut());
        satisfice_program_bind(program, ptrs.as_ptr(), 4, &mut binding, null_mut());
        satisfice_machine_new(&mut machine);
        let run = |seed| {
            let mut d = std::mem::MaybeUninit::<SatisficeDecision>::uninit();
            let status = satisfice_machine_run(
                machine,
                program,
                binding,
                cues.as_ptr(),
                4,
                seed,
                0,
                d.as_mut_ptr(),
                null_mut(),
            );
            assert_eq!(status, SatisficeStatus::Ok);
            assert!(d.assume_init().accepted);
        };
        for seed in 0..10 {
            run(seed);
        }
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        for seed in 10..1000 {
            run(seed);
        }
        assert_eq!(
            ALLOCATIONS.load(Ordering::Relaxed) - before,
            0,
            "allocations in 990 warm runs"
        );
    }
}

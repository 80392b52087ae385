//! The online forward filter (every memory) and the online Viterbi decoder do not allocate
//! once constructed: an update touches only the buffers made by `new`, for categorical,
//! exponential and truncated exponential emissions, with missing dimensions and impossible
//! observations.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use intent_teleop::intent::{
    Categorical, Exponential, Hmm, Memory, OnlineForward, OnlineViterbi, TruncatedExponential,
};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

const PI: [f64; 3] = [0.6, 0.3, 0.1];
const A: [[f64; 3]; 3] = [[0.9, 0.05, 0.05], [0.1, 0.8, 0.1], [0.0, 0.2, 0.8]];

fn memories() -> [Memory; 3] {
    [
        Memory::Full,
        Memory::Forgetting { factor: 0.95 },
        Memory::Window { ticks: 7 },
    ]
}

#[test]
fn the_counter_counts() {
    let before = allocations();
    let v = std::hint::black_box(vec![1u8; 16]);
    assert_eq!(allocations(), before + 1);
    drop(v);
}

#[test]
fn categorical_updates_do_not_allocate() {
    let b = Categorical::new(&[[0.7, 0.3, 0.0], [0.2, 0.5, 0.3], [0.1, 0.1, 0.8]]).unwrap();
    let hmm = Hmm::new(&PI, &A, b).unwrap();
    let seq: Vec<usize> = (0..500).map(|t| (t * 7 + t / 3) % 3).collect();
    for memory in memories() {
        let mut f = OnlineForward::for_model(&hmm, memory).unwrap();
        let mut v = OnlineViterbi::for_model(&hmm).unwrap();
        let before = allocations();
        for x in &seq {
            f.update(&hmm, x).unwrap();
            v.update(&hmm, x).unwrap();
        }
        f.update_log_emissions(&hmm, &[0.0, -1.0, -2.0]).unwrap();
        v.update_log_emissions(&hmm, &[0.0, -1.0, -2.0]).unwrap();
        // Impossible in every state (zero in every state's emission), then carrying on.
        f.update_log_emissions(&hmm, &[f64::NEG_INFINITY; 3])
            .unwrap();
        v.update_log_emissions(&hmm, &[f64::NEG_INFINITY; 3])
            .unwrap();
        f.update(&hmm, &1).unwrap();
        v.update(&hmm, &1).unwrap();
        f.reset();
        v.reset();
        assert_eq!(allocations(), before, "{memory:?}");
    }
}

#[test]
fn vector_updates_do_not_allocate() {
    let rates = [
        [1.0, 5.0, 2.0, 0.5],
        [3.0, 1.0, 4.0, 2.0],
        [0.7, 0.7, 9.0, 1.5],
    ];
    let e = Hmm::new(&PI, &A, Exponential::new(&rates).unwrap()).unwrap();
    let signed = [
        [1.0, -5.0, 0.0, 0.5],
        [3.0, 1.0, -4.0, 2.0],
        [0.7, 0.7, 9.0, -1.5],
    ];
    let t = Hmm::new(&PI, &A, TruncatedExponential::new(&signed, 2.0).unwrap()).unwrap();
    let seq: Vec<[f64; 4]> = (0..400)
        .map(|i| {
            let x = (i as f64 * 0.37).sin().abs() * 1.9;
            let missing = if i % 5 == 0 { f64::NAN } else { x * 0.5 };
            [x, missing, 1.9 - x, 0.1]
        })
        .collect();
    for memory in memories() {
        let (mut fe, mut ve) = (
            OnlineForward::for_model(&e, memory).unwrap(),
            OnlineViterbi::for_model(&e).unwrap(),
        );
        let (mut ft, mut vt) = (
            OnlineForward::for_model(&t, memory).unwrap(),
            OnlineViterbi::for_model(&t).unwrap(),
        );
        let before = allocations();
        for x in &seq {
            fe.update(&e, x).unwrap();
            ve.update(&e, x).unwrap();
            ft.update(&t, x).unwrap();
            vt.update(&t, x).unwrap();
        }
        assert_eq!(allocations(), before, "{memory:?}");
    }
}

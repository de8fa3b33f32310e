//! The RTL's side of the project (rtl/, docs/rtl.md): the one generator of the RTL's look-up
//! tables and profile header ([`tables`], the library behind `proof tables`), the packing of a
//! command stream into the test bench's command words ([`words`]), the expected per-processor
//! intensities and cycles from the golden model and the timing model ([`expect`]), and the
//! Verilator build and run ([`verilator`]).

pub mod expect;
pub mod frame;
pub mod tables;
pub mod verilator;
pub mod words;

//! clarabel's SDP calls BLAS/LAPACK through `blas-src`/`lapack-src` without a backend;
//! the system's OpenBLAS (Debian `libopenblas-dev`, installed by `scripts/setup`) provides them.
fn main() {
    println!("cargo:rustc-link-lib=openblas");
}

// Private: Fortran prototypes of the SLICOT 5.0 routines aftc calls (gfortran ABI: every argument
// by reference, column-major arrays, LOGICAL as int, hidden string lengths appended last).
#pragma once

#include <complex>

extern "C" {

void sb10fd_(const int* n, const int* m, const int* np, const int* ncon, const int* nmeas,
             const double* gamma, const double* a, const int* lda, const double* b, const int* ldb,
             const double* c, const int* ldc, const double* d, const int* ldd, double* ak,
             const int* ldak, double* bk, const int* ldbk, double* ck, const int* ldck, double* dk,
             const int* lddk, double* rcond, const double* tol, int* iwork, double* dwork,
             const int* ldwork, int* bwork, int* info);

// Debian's SLICOT 5.0 AB13DD has no BWORK argument (NOTES.md).
void ab13dd_(const char* dico, const char* jobe, const char* equil, const char* jobd,
             const int* n, const int* m, const int* p, double* fpeak, const double* a,
             const int* lda, const double* e, const int* lde, const double* b, const int* ldb,
             const double* c, const int* ldc, const double* d, const int* ldd, double* gpeak,
             const double* tol, int* iwork, double* dwork, const int* ldwork,
             std::complex<double>* cwork, const int* lcwork, int* info, int dico_len,
             int jobe_len, int equil_len, int jobd_len);

void sb02md_(const char* dico, const char* hinv, const char* uplo, const char* scal,
             const char* sort, const int* n, double* a, const int* lda, double* g, const int* ldg,
             double* q, const int* ldq, double* rcond, double* wr, double* wi, double* s,
             const int* lds, double* u, const int* ldu, int* iwork, double* dwork,
             const int* ldwork, int* bwork, int* info, int dico_len, int hinv_len, int uplo_len,
             int scal_len, int sort_len);

void sb10hd_(const int* n, const int* m, const int* np, const int* ncon, const int* nmeas, const double* a,
             const int* lda, const double* b, const int* ldb, const double* c, const int* ldc, const double* d,
             const int* ldd, double* ak, const int* ldak, double* bk, const int* ldbk, double* ck,
             const int* ldck, double* dk, const int* lddk, double* rcond, const double* tol, int* iwork,
             double* dwork, const int* ldwork, int* bwork, int* info);

void sb03md_(const char* dico, const char* job, const char* fact, const char* trana, const int* n, double* a,
             const int* lda, double* u, const int* ldu, double* c, const int* ldc, double* scale, double* sep,
             double* ferr, double* wr, double* wi, int* iwork, double* dwork, const int* ldwork, int* info,
             int dico_len, int job_len, int fact_len, int trana_len);
}

// Linked into every executable of the sanitizer build (AMBC_SANITIZE=ON).
// CLN allocates its number tables once at start-up and never frees them, on
// purpose; LeakSanitizer would report that in every test binary.
extern "C" const char* __lsan_default_suppressions() { return "leak:libcln.so\nleak:libginac.so\n"; }

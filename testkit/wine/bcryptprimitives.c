/* A stand-in for Windows 10's bcryptprimitives.dll, for Wine 8 only, which lacks
 * it: Rust's standard library takes its random bytes from ProcessPrng. The tests
 * put this DLL beside quadleg-fmi-host.exe; real Windows 10 and later have it.
 * RtlGenRandom (advapi32's SystemFunction036) is the older call for the same. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length)
{
    while (length > 0) {
        ULONG chunk = length > 0x7fffffff ? 0x7fffffff : (ULONG)length;
        if (!SystemFunction036(data, chunk))
            return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}

/* Memory bandwidth of the machine, to judge whether a kernel pass is bound by it
 * (docs/BENCHMARKS.md, Fourteenth round). Streams b[i] = a[i]*c + b[i] over two 256 MB arrays.
 *
 *   gcc -O2 -fopenmp benches/memory_bandwidth.c -o target/memory_bandwidth
 *   OMP_NUM_THREADS=1 target/memory_bandwidth; OMP_NUM_THREADS=2 target/memory_bandwidth
 */
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>

int main(void) {
    size_t n = 32u * 1024 * 1024; /* doubles per array */
    double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    if (!a || !b) {
        fprintf(stderr, "memory_bandwidth: cannot allocate 512 MB\n");
        return 1;
    }
#pragma omp parallel for
    for (size_t i = 0; i < n; i++) {
        a[i] = 1.0;
        b[i] = 2.0;
    }
    for (int rep = 0; rep < 3; rep++) {
        double t0 = omp_get_wtime();
#pragma omp parallel for
        for (size_t i = 0; i < n; i++) b[i] = a[i] * 1.0000001 + b[i];
        double t1 = omp_get_wtime();
        printf("threads %d: %.1f GB/s (two arrays read, one written)\n", omp_get_max_threads(),
               3.0 * n * sizeof *a / (t1 - t0) / 1e9);
    }
    free(a);
    free(b);
    return 0;
}

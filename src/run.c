/* run: to be written */
typedef int elbow_run_placeholder_;

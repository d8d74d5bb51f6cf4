/* output: to be written */
typedef int elbow_output_placeholder_;

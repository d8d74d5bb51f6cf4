/* path: to be written */
typedef int elbow_path_placeholder_;

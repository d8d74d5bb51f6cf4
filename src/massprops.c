/* massprops: to be written */
typedef int elbow_massprops_placeholder_;

/* mesh: to be written */
typedef int elbow_mesh_placeholder_;

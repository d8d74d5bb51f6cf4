/* render: to be written */
typedef int elbow_render_placeholder_;

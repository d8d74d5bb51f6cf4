/* scene: to be written */
typedef int elbow_scene_placeholder_;

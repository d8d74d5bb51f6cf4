model: {bodies: {humerus: {mass: 1}}

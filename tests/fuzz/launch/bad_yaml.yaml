launch: [

"""The experiments on the observers and the robots: the paper's evaluation (`evaluation`, its report in
`evaluation_report`, the issue's `targets`), the behaviour signatures (`signatures`, the runs they judge in
`signature_runs`, their report in `signature_report`) and the comparison with the paper's videos
(`paper_videos`). Every discrete run they need comes from one run store (`socialmdp.run_store`).
"""

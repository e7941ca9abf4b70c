"""The pipeline: `Design` chains the stages and keeps what each produced."""
